"""A subscription whose callback gets each sample's publisher GID, under either executor.

rclpy 7.1.6 (Jazzy) gives a callback's message info no publisher GID (only the time stamps
and sequence numbers), and its EventsExecutor fails (SystemError) on a callback that takes
the message info at all. This wraps an ordinary subscription in a Waitable, which both
executors run: the subscription is taken off the node's list (so no executor takes it as a
subscription), and the waitable takes every waiting sample itself with rcl's
`rcl_take_serialized_message` (through ctypes, on the subscription handle's rcl pointer),
whose `rmw_message_info_t` holds the publisher GID.
"""

from __future__ import annotations

import ctypes
from typing import Callable

from rclpy.node import Node
from rclpy.serialization import deserialize_message
from rclpy.waitable import NumberOfEntities, Waitable

__all__ = ['InfoSubscription', 'destroy_info_subscriptions']

GID_SIZE = 16            # RMW_GID_STORAGE_SIZE
TAKE_FAILED = 401        # RCL_RET_SUBSCRIPTION_TAKE_FAILED: nothing to take
INITIAL_CAPACITY = 1024  # bytes; rmw grows the buffer as needed


class _Gid(ctypes.Structure):
    _fields_ = [('implementation_identifier', ctypes.c_char_p),
                ('data', ctypes.c_uint8 * GID_SIZE)]


class _MessageInfo(ctypes.Structure):
    """rmw_message_info_t (rmw/types.h, Jazzy)."""

    _fields_ = [('source_timestamp', ctypes.c_int64), ('received_timestamp', ctypes.c_int64),
                ('publication_sequence_number', ctypes.c_uint64),
                ('reception_sequence_number', ctypes.c_uint64), ('publisher_gid', _Gid),
                ('from_intra_process', ctypes.c_bool)]


class _Allocator(ctypes.Structure):
    _fields_ = [('allocate', ctypes.c_void_p), ('deallocate', ctypes.c_void_p),
                ('reallocate', ctypes.c_void_p), ('zero_allocate', ctypes.c_void_p),
                ('state', ctypes.c_void_p)]


class _Uint8Array(ctypes.Structure):
    """rcutils_uint8_array_t, alias rcl_serialized_message_t."""

    _fields_ = [('buffer', ctypes.POINTER(ctypes.c_uint8)), ('buffer_length', ctypes.c_size_t),
                ('buffer_capacity', ctypes.c_size_t), ('allocator', _Allocator)]


def _library(name: str):
    """A shared library the process has loaded already (rclpy loads rcl), by file name."""
    try:
        with open('/proc/self/maps', encoding='utf-8', errors='replace') as maps:
            for line in maps:
                path = line.split()[-1]
                if path.rsplit('/', 1)[-1].startswith(name):
                    return ctypes.CDLL(path)
    except OSError:
        pass
    return ctypes.CDLL(name)


_RCL = None


def _rcl():
    """(rcl_take_serialized_message, rcutils uint8 array init and fini), bound once."""
    global _RCL
    if _RCL is None:
        rcl, rcutils = _library('librcl.so'), _library('librcutils.so')
        take = rcl.rcl_take_serialized_message
        take.argtypes = [ctypes.c_void_p, ctypes.POINTER(_Uint8Array),
                         ctypes.POINTER(_MessageInfo), ctypes.c_void_p]
        take.restype = ctypes.c_int32
        allocator = rcutils.rcutils_get_default_allocator
        allocator.restype = _Allocator
        init = rcutils.rcutils_uint8_array_init
        init.argtypes = [ctypes.POINTER(_Uint8Array), ctypes.c_size_t,
                         ctypes.POINTER(_Allocator)]
        init.restype = ctypes.c_int32
        fini = rcutils.rcutils_uint8_array_fini
        fini.argtypes = [ctypes.POINTER(_Uint8Array)]
        fini.restype = ctypes.c_int32
        _RCL = (take, allocator, init, fini)
    return _RCL


class InfoSubscription(Waitable):
    """Calls callback(message, info) for each sample of topic: message as CDR bytes (raw)
    or deserialized; info a dict with `publisher_gid` (16 bytes), `source_timestamp`,
    `received_timestamp` (ns) and `publication_sequence_number`."""

    def __init__(self, node: Node, msg_type, topic: str, qos, callback: Callable,
                 raw: bool = False) -> None:
        self.subscription = node.create_subscription(msg_type, topic, _unused, qos, raw=raw)
        node._subscriptions.remove(self.subscription)   # taken here, not by the executor
        super().__init__(node.default_callback_group)
        self._callback, self._raw, self._index = callback, raw, None
        self._msg_type = msg_type
        take, allocator, init, _ = _rcl()
        self._take = take
        self._buffer, self._info = _Uint8Array(), _MessageInfo()
        self._allocator = allocator()
        if init(ctypes.byref(self._buffer), INITIAL_CAPACITY, ctypes.byref(self._allocator)):
            raise MemoryError('cannot allocate a serialized message buffer')
        node.add_waitable(self)

    def __enter__(self):
        return self.subscription.handle.__enter__()

    def __exit__(self, *exc):
        return self.subscription.handle.__exit__(*exc)

    def is_ready(self, wait_set) -> bool:
        """Whether the subscription has a sample (classic executor's wait set)."""
        return self._index is not None and wait_set.is_ready('subscription', self._index)

    def take_data(self):
        """Every sample waiting, as (CDR bytes, info) pairs."""
        taken = []
        with self.subscription.handle:
            pointer = self.subscription.handle.pointer
            while True:
                ret = self._take(pointer, ctypes.byref(self._buffer), ctypes.byref(self._info),
                                 None)
                if ret == TAKE_FAILED:
                    return taken
                if ret != 0:
                    raise RuntimeError(f'rcl_take_serialized_message failed ({ret}) on '
                                       f'{self.subscription.topic_name}')
                info = self._info
                taken.append((ctypes.string_at(self._buffer.buffer, self._buffer.buffer_length),
                              {'publisher_gid': bytes(info.publisher_gid.data),
                               'source_timestamp': info.source_timestamp,
                               'received_timestamp': info.received_timestamp,
                               'publication_sequence_number':
                                   info.publication_sequence_number}))

    async def execute(self, taken_data) -> None:
        """Call the callback for each taken sample, in order."""
        for data, info in taken_data or ():
            self._callback(data if self._raw else deserialize_message(data, self._msg_type),
                           info)

    def get_num_entities(self) -> NumberOfEntities:
        """One subscription."""
        return NumberOfEntities(1, 0, 0, 0, 0, 0)

    def add_to_wait_set(self, wait_set) -> None:
        """Add the subscription to the wait set."""
        self._index = wait_set.add_subscription(self.subscription.handle)

    def destroy(self, node: Node) -> None:
        """Remove the waitable, destroy the subscription, free the buffer."""
        node.remove_waitable(self)
        self.subscription.destroy()
        _rcl()[3](ctypes.byref(self._buffer))


def destroy_info_subscriptions(node: Node) -> None:
    """Destroy every InfoSubscription of node. Call before node.destroy_node(), which knows
    neither the waitables nor their subscriptions (taken off its list): left alone, they keep
    the node's handle, and its DDS endpoints, alive until the process ends."""
    for waitable in list(node.waitables):
        if isinstance(waitable, InfoSubscription):
            waitable.destroy(node)


def _unused(_message) -> None:
    """The wrapped subscription's own callback, never called."""
