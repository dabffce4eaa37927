#!/usr/bin/env python3
"""hso-view bounded before authentication (issue 27), over raw sockets: the token is checked
before any body byte is read, in every transfer encoding; bodies over 1 MiB, headers over 16 KiB
or 64 fields, a Host that is not this machine's, and a body where none belongs are refused;
idle and slow connections are closed by their deadlines and do not hold up a normal request;
a connection over the cap is closed at once. Deterministic: statuses, messages and closed
connections (socket timeouts only guard against a hang). The timed load (latency, RSS) is
view_load.py.

usage: view_limits_test.py HSO_VIEW DATA_DIR [--without-limit-options]
(--without-limit-options: for an hso-view older than these options, as docs/ROBUSTNESS.md runs
e37bf61's: its default deadlines, and the cap case skipped)"""
import os
import socket
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from view_server import View  # noqa: E402

TF = b"0 1 1 1 0\n255 1 1 1 0.5\n"
GUARD = 30  # seconds a socket may wait before the test calls it a hang
failures = []


def check(what, ok, detail=""):
    print(("ok   " if ok else "FAIL ") + what + (f": {detail}" if detail and not ok else ""))
    if not ok:
        failures.append(what)


def connect(v):
    s = socket.create_connection(("127.0.0.1", v.port), timeout=GUARD)
    return s


def read_response(s, pending=None):
    """(status, headers dict, body) of one response, or (None, {}, b"") if the server closed first.
    `pending` (a bytearray) keeps what arrived after the response, for the next one."""
    data = bytes(pending or b"")
    while b"\r\n\r\n" not in data:
        try:
            chunk = s.recv(65536)
        except (ConnectionResetError, BrokenPipeError):
            chunk = b""
        if not chunk:
            return None, {}, b""
        data += chunk
    head, body = data.split(b"\r\n\r\n", 1)
    lines = head.decode("latin-1").split("\r\n")
    headers = {k.strip().lower(): v.strip() for k, v in (line.split(":", 1) for line in lines[1:])}
    length = int(headers.get("content-length", "0"))
    while len(body) < length:
        chunk = s.recv(65536)
        if not chunk:
            break
        body += chunk
    if pending is not None:
        pending[:] = body[length:]
    return int(lines[0].split()[1]), headers, body[:length]


def closed_by_server(s):
    """True once the server has closed the connection (EOF or reset), reading what is left."""
    try:
        while True:
            chunk = s.recv(65536)
            if not chunk:
                return True
    except (ConnectionResetError, BrokenPipeError):
        return True
    except socket.timeout:
        return False


def head(v, method, path, fields, host=True):
    lines = [f"{method} {path} HTTP/1.1"]
    if host:
        lines.append(f"Host: 127.0.0.1:{v.port}")
    lines += fields
    return ("\r\n".join(lines) + "\r\n\r\n").encode()


def exchange(v, data, send_more=None):
    """Sends data (then send_more() in a thread, errors ignored) and reads one response."""
    s = connect(v)
    s.sendall(data)
    if send_more:
        threading.Thread(target=send_more, args=(s,), daemon=True).start()
    status, headers, body = read_response(s)
    return status, headers, body, s


def main():
    hso_view, data = os.path.abspath(sys.argv[1]), sys.argv[2]
    old = "--without-limit-options" in sys.argv[3:]
    volume = os.path.join(data, "tooth_103x94x161_uint8.raw.gz")
    if not os.path.exists(volume):
        print(f"SKIP: {volume} is missing")
        return 77
    with View(hso_view, volume, *([] if old else ["--idle-timeout", "1.5", "--request-deadline", "3"])) as v:
        tok = f"X-HSO-Token: {v.token}"
        frame = "/api/frame?w=32&h=32"

        # The token before the body: only the head is sent, the answer comes and the line closes.
        for what, fields in [("chunked", ["Transfer-Encoding: chunked"]), ("300 MB long", ["Content-Length: 314572800"])]:
            status, _, body, s = exchange(v, head(v, "POST", frame, ["Content-Type: text/plain"] + fields))
            check(f"a {what} POST without the token is refused before its body", status == 403 and b"token" in body,
                  f"{status} {body!r}")
            check(f"... and the connection closed", closed_by_server(s))
        status, _, body, _ = exchange(v, head(v, "POST", frame, ["Content-Type: text/plain", tok, "Content-Length: 314572800"]))
        check("a 300 MB Content-Length with the token is refused before its body",
              status == 413 and b"over the 1048576 byte limit" in body, f"{status} {body!r}")

        def chunks(s, total=3 << 20):
            piece = b"%x\r\n" % (1 << 16) + b"0" * (1 << 16) + b"\r\n"
            try:
                for _ in range(total >> 16):
                    s.sendall(piece)
            except OSError:
                pass
        status, _, body, _ = exchange(v, head(v, "POST", frame, ["Content-Type: text/plain", tok, "Transfer-Encoding: chunked"]),
                                      chunks)
        check("a chunked body over 1 MiB with the token is refused", status == 413 and b"byte limit" in body,
              f"{status} {body!r}")
        small = b"".join(b"%x\r\n" % len(p) + p + b"\r\n" for p in (TF[:5], TF[5:12], TF[12:])) + b"0\r\n\r\n"
        status, headers, body, _ = exchange(v, head(v, "POST", frame, ["Content-Type: text/plain", tok,
                                                                       "Transfer-Encoding: chunked"]) + small)
        check("a chunked transfer function within the limit renders", status == 200 and body[:4] == b"\x89PNG",
              f"{status} {body[:60]!r}")
        status, _, body, _ = exchange(v, head(v, "GET", "/", ["Content-Length: 5"]) + b"hello")
        check("a body where none belongs is refused", status == 413 and b"takes no body" in body, f"{status} {body!r}")

        # Headers: bytes and fields.
        fields = [f"X-Field-{i}: {i}" for i in range(63)]  # with Host: 64
        status, _, _, _ = exchange(v, head(v, "GET", "/api/status", [tok] + fields[:62]))
        check("64 header fields are read", status == 200, str(status))
        status, _, body, _ = exchange(v, head(v, "GET", "/api/status", [tok] + fields))
        check("65 header fields are refused", status == 431 and b"header fields" in body, f"{status} {body!r}")
        status, _, body, _ = exchange(v, head(v, "GET", "/api/status", [tok, "X-Big: " + "a" * (17 << 10)]))
        check("a 17 KiB header is refused", status == 431 and b"16384 byte limit" in body, f"{status} {body!r}")

        def endless_headers(s):
            try:
                for i in range(40 << 10):  # 40 MB of fields, as the attack sent
                    s.sendall(b"X-Many-%d: %s\r\n" % (i, b"b" * 1000))
            except OSError:
                pass
        status, _, body, s = exchange(v, f"GET /api/status HTTP/1.1\r\nHost: 127.0.0.1:{v.port}\r\n".encode(),
                                      endless_headers)
        check("40 MB of header fields are refused at the limit", status == 431, f"{status} {body!r}")
        check("... and the connection closed", closed_by_server(s))

        # Host: DNS rebinding gives a page of another site this server's address under its own name.
        status, _, body, _ = exchange(v, head(v, "GET", "/", ["Host: attacker.example:%d" % v.port], host=False))
        check("a Host naming another site is refused", status == 403 and b"DNS rebinding" in body, f"{status} {body!r}")
        status, _, body, _ = exchange(v, head(v, "GET", "/api/status", [tok, "Host: attacker.example"], host=False))
        check("... on /api/ too, with the token", status == 403, str(status))
        for name in ["localhost:%d" % v.port, "LOCALHOST", "127.0.0.1", "[::1]:%d" % v.port]:
            status, _, _, _ = exchange(v, head(v, "GET", "/", ["Host: " + name], host=False))
            check(f"Host {name} is served", status == 200, str(status))
        status, _, body, _ = exchange(v, head(v, "GET", "/", [], host=False))
        check("a request without Host is refused", status == 400 and b"Host" in body, f"{status} {body!r}")

        # Keep-alive: two requests on one connection.
        s = connect(v)
        s.sendall(head(v, "GET", "/api/status", [tok]) * 2)
        pending = bytearray()
        first, second = read_response(s, pending)[0], read_response(s, pending)[0]
        check("two requests on one connection are both answered", first == 200 and second == 200, f"{first} {second}")
        s.close()

        # Deadlines: an idle connection and a slow header are closed.
        s = connect(v)
        check("an idle connection is closed after --idle-timeout", closed_by_server(s))
        s = connect(v)
        stop = threading.Event()

        def drip(sock):
            try:
                for b in b"GET /api/status HTTP/1.1\r\nX-Slow: " + b"a" * 1000:
                    if stop.wait(0.2):
                        return
                    sock.send(bytes([b]))
            except OSError:
                pass
        threading.Thread(target=drip, args=(s,), daemon=True).start()
        check("a header sent a byte at a time is cut off at --request-deadline", closed_by_server(s))
        stop.set()

        # 64 idle and 64 slow connections do not hold up a normal request.
        idle = [connect(v) for _ in range(64)]
        stop = threading.Event()
        slow = [connect(v) for _ in range(64)]
        for sock in slow:
            threading.Thread(target=drip, args=(sock,), daemon=True).start()
        s = connect(v)
        s.settimeout(10)
        s.sendall(head(v, "GET", "/api/status", [tok, "Connection: close"]))
        try:
            status = read_response(s)[0]
        except socket.timeout:
            status = "no answer within 10 s"
        check("a normal request is answered while 64 idle and 64 slow connections are open", status == 200, str(status))
        stop.set()
        for sock in idle + slow:
            sock.close()
        code, _, out, err = v.stop()
        check("hso-view stops cleanly after all that", code == 0 and err == "", f"{code} {err!r}")

    # The connection cap: one more is closed at once; the ones open keep working.
    if old:
        print(f"{len(failures)} failures" if failures else "all passed")
        return 1 if failures else 0
    with View(hso_view, volume, "--max-connections", "4") as v:
        held = [connect(v) for _ in range(4)]
        extra = connect(v)
        check("a connection over --max-connections is closed at once", closed_by_server(extra))
        held[0].sendall(head(v, "GET", "/api/status", [f"X-HSO-Token: {v.token}"]))
        check("a connection within the cap is served", read_response(held[0])[0] == 200)
        for sock in held:
            sock.close()
        status = None
        for _ in range(50):  # the server sees the closes on its own time
            s = connect(v)
            s.sendall(head(v, "GET", "/api/status", [f"X-HSO-Token: {v.token}", "Connection: close"]))
            status = read_response(s)[0]
            if status == 200:
                break
            time.sleep(0.1)
        check("once they close, new connections are served", status == 200, str(status))

    print(f"{len(failures)} failures" if failures else "all passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
