import sys

from fuzzyarm.cli import main

sys.exit(main())
