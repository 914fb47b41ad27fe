"""The report's studies as functions: configuration in, tidy results (and files) out."""
