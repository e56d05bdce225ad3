"""The FMU's model out of the host's process: a worker that the project's FMI 2.0 binary
(fmi2_python.c) starts in the Python the FMU records (resources/python.txt) or the one named by
PLANING_FMU_PYTHON, when the host's own Python cannot run the FMU (it lacks a package, it is too
old) or when PLANING_FMU_PROCESS=out asks for it.  One worker per FMU instance.

It holds one :class:`planing_fmi2.Instance` (the same adapter the binary drives in process) and
answers the binary's calls over the stream socket it inherits as a file descriptor (argv[1]).
Standard library only.  A frame is a little-endian u32 length, then the body:

- a call: u8 length of the method's name, the name (ASCII), then its arguments, each a tag byte
  and its value: ``l`` an i64, ``d`` an f64, ``b`` bytes (u32 length, the bytes), ``w`` a
  writable buffer of the host's (u32 length; the worker answers its content);
- the answer: the method's i64 result, u32 length and the bytes of the call's output (the ``w``
  buffer, the strings of a get_string, a serialised state, a float), then u32 count and the
  messages the call left (each u32 length and the bytes of ``Instance.pop_log`` and a NUL).

The worker ends when the binary frees the instance (``free``) or closes the socket (the host
ended, or died): it never outlives its host waiting for a call.  A Ctrl-C of the host's terminal
reaches it too: inside a call the adapter reports it (the binary hands it to the host), between
calls it is ignored.
"""
import importlib.util
import os
import struct
import sys

MAX_FRAME = 1 << 28        # 256 MiB: a call or an answer beyond it is not one of the binary's
# the methods the binary calls (nothing else of the adapter is reachable through the socket)
METHODS = {"status", "set_logging", "setup_experiment", "enter_initialization_mode", "exit_initialization_mode",
           "terminate", "reset", "free", "do_step", "get_real", "get_integer", "get_boolean", "set_real",
           "set_integer", "set_boolean", "get_string", "set_string", "get_state", "set_state", "free_state",
           "serialize_state", "deserialize_state", "last_successful_time", "terminated"}
_U32 = struct.Struct("<I")
_I64 = struct.Struct("<q")
_F64 = struct.Struct("<d")


def _read_exact(fd, n):
    """n bytes from fd, or None at the end of the stream (the binary closed it)."""
    chunks, got = [], 0
    while got < n:
        try:
            b = os.read(fd, min(n - got, 1 << 20))
        except KeyboardInterrupt:      # a Ctrl-C between calls: not ours to act on
            continue
        except InterruptedError:
            continue
        if not b:
            return None
        chunks.append(b)
        got += len(b)
    return b"".join(chunks)


def _write_all(fd, data):
    view = memoryview(data)
    while view:
        try:
            n = os.write(fd, view)
        except (KeyboardInterrupt, InterruptedError):
            continue
        view = view[n:]


def _parse(body):
    """(method, arguments, the writable buffers) of a call's body."""
    n = body[0]
    method = body[1:1 + n].decode("ascii")
    pos, args, writable = 1 + n, [], []
    while pos < len(body):
        tag = body[pos:pos + 1]
        pos += 1
        if tag == b"l":
            args.append(_I64.unpack_from(body, pos)[0])
            pos += 8
        elif tag == b"d":
            args.append(_F64.unpack_from(body, pos)[0])
            pos += 8
        elif tag in (b"b", b"w"):
            size = _U32.unpack_from(body, pos)[0]
            pos += 4
            if tag == b"b":
                if pos + size > len(body):
                    raise ValueError("a bytes argument past the end of the call")
                args.append(memoryview(body)[pos:pos + size])
                pos += size
            else:
                if size > MAX_FRAME:
                    raise ValueError("a buffer of %d bytes" % size)
                buf = bytearray(size)
                writable.append(buf)
                args.append(memoryview(buf))
        else:
            raise ValueError("an argument tag %r" % tag)
    return method, args, writable


def _answer(inst, method, result, writable):
    out = b""
    if writable:
        out = bytes(writable[0])
    elif method == "get_string" and inst is not None:
        out = inst.strbuf
    elif method == "serialize_state" and inst is not None:
        out = inst.blob
    elif method == "last_successful_time":
        out, result = _F64.pack(float(result)), 0
    logs = []
    while inst is not None and inst.logs:
        logs.append(inst.pop_log() + b"\0")
    parts = [_I64.pack(int(result)), _U32.pack(len(out)), out, _U32.pack(len(logs))]
    for m in logs:
        parts += [_U32.pack(len(m)), m]
    body = b"".join(parts)
    return _U32.pack(len(body)) + body


def _adapter():
    here = os.path.dirname(os.path.abspath(__file__))
    spec = importlib.util.spec_from_file_location("planing_fmi2", os.path.join(here, "planing_fmi2.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def serve(fd):
    adapter = _adapter()
    inst = None
    while True:
        head = _read_exact(fd, 4)
        if head is None:
            return 0                    # the binary closed the socket: the host ended
        size = _U32.unpack(head)[0]
        if size < 2 or size > MAX_FRAME:
            sys.stderr.write("planing FMU worker: a call frame of %d bytes: ended\n" % size)
            return 2
        body = _read_exact(fd, size)
        if body is None:
            return 0
        method, args, writable = _parse(body)
        if method == "new":             # resources, instance name, GUID, name, visible, logging on
            r_, name, guid, name2 = (bytes(a).decode("utf-8") for a in args[:4])
            inst = adapter.Instance(r_, name, guid, name2, args[4], args[5])
            result = inst.status()
        elif method in METHODS and inst is not None:
            try:
                result = getattr(inst, method)(*args)
            except KeyboardInterrupt:   # (between the adapter's own guards)
                result = adapter.ERROR | adapter.INTERRUPTED
            except Exception as e:      # (the adapter returns statuses; an exception is its own bug)
                inst._log(adapter.ERROR, "logStatusError", "%s: %s failed in the worker: %s"
                          % (inst.name, method, adapter._text(e)))
                result = adapter.ERROR | adapter.HAS_LOGS
        else:
            sys.stderr.write("planing FMU worker: the call %r is not one of the adapter's: ended\n" % method)
            return 2
        _write_all(fd, _answer(inst, method, result, writable))
        if method == "free":
            return 0


if __name__ == "__main__":
    sys.exit(serve(int(sys.argv[1])))
