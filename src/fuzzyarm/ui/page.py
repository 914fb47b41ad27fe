"""What the workbench's panels share: notifications and reading an upload."""

from __future__ import annotations

import traceback
from collections.abc import Callable
from typing import TypeVar

from fuzzyarm.infra.errors import FuzzyarmError

T = TypeVar("T")


def notify(client, title: str, body: str, color: str = "red") -> None:
    """A notification in the page of ``client`` (none without a client)."""
    if client is not None:
        client.add_notification(title, body, auto_close_seconds=6.0, color=color)


def read_upload(event, parse: Callable[[str, bytes], T], what: str) -> T | None:
    """``parse(name, content)`` of the file an upload button received, or None after a
    notification "<what> rejected" saying why (a reader's bug included: the page stays)."""
    upload = event.target.value
    try:
        return parse(upload.name, upload.content)
    except FuzzyarmError as exc:
        notify(event.client, f"{what} rejected", str(exc))
    except Exception as exc:
        traceback.print_exc()
        notify(event.client, f"{what} rejected", f"{type(exc).__name__}: {exc}")
    return None
