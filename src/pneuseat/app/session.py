"""Which request of each page is the newest: a newer one cancels the older, which stops at its next checkpoint.

Each browser tab sends its client id and an increasing sequence number with every request. The :class:`Latest`
object belongs to one server (no global state); its lock makes it safe for the server's threads.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable

#: Clients remembered at most (the oldest forgotten first): a page that comes back starts a new sequence anyway.
MAX_CLIENTS = 256


class Latest:
    """The newest sequence number of each client."""

    def __init__(self, max_clients: int = MAX_CLIENTS):
        self._lock = threading.Lock()
        self._seq: OrderedDict[str, int] = OrderedDict()
        self._max = max_clients

    def start(self, client: str, seq: int) -> Callable[[], bool]:
        """Register request ``seq`` of ``client`` (cancelling its older ones); returns its ``cancelled()``."""
        with self._lock:
            if seq >= self._seq.get(client, -1):
                self._seq[client] = seq
            self._seq.move_to_end(client)
            while len(self._seq) > self._max:
                self._seq.popitem(last=False)
        return lambda: self.newest(client) > seq

    def newest(self, client: str) -> int:
        with self._lock:
            return self._seq.get(client, -1)
