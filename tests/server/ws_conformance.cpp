// An Autobahn-style WebSocket conformance run against /ws (and /foxglove, for the limit at the
// frame header), from RFC 6455, with raw frames on a plain POSIX socket so that no client
// library can mend a bad frame. Not the Autobahn test suite (it needs Python 2.7 and Docker,
// neither of which this project has): a case set in its spirit.
//   ws_conformance PORT [--expect-fail ID,ID,...]
// Prints one line per case and "Autobahn-style N/M passed". Exits 0 when exactly the cases named
// by --expect-fail fail (none by default) and every other case passes, 1 otherwise, 2 on bad
// arguments: a run against a server started with a broken limit must fail those cases and no
// others, so a server that never started, or fails for another reason, is not mistaken for it.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <functional>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

int g_port = 0;

/// Case ids made in loops need stable storage.
const char* id(std::string s) {
  static std::deque<std::string> ids;
  ids.push_back(std::move(s));
  return ids.back().c_str();
}

/// A connection with blocking reads that time out.
class Conn {
 public:
  Conn() {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(g_port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    timeval tv{3, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    int one = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    ok_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~Conn() { ::close(fd_); }
  bool ok() const { return ok_; }
  void send(const std::string& bytes) {
    std::size_t off = 0;
    while (off < bytes.size()) {
      const ssize_t n = ::send(fd_, bytes.data() + off, bytes.size() - off, MSG_NOSIGNAL);
      if (n <= 0) return;
      off += static_cast<std::size_t>(n);
    }
  }
  /// Reads until `want` bytes are buffered; false on timeout or close.
  bool fill(std::size_t want) {
    char buf[65536];
    while (in_.size() < want) {
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) return false;
      in_.append(buf, static_cast<std::size_t>(n));
    }
    return true;
  }
  std::string& in() { return in_; }
  /// One recv() past what is buffered (a timeout gives -1 with EAGAIN).
  ssize_t recv_some(char* buf, std::size_t size) { return ::recv(fd_, buf, size, 0); }
  /// Waits up to `ms` for something to read; true when there is (data, end or error).
  bool readable(int ms) {
    pollfd p{fd_, POLLIN, 0};
    return ::poll(&p, 1, ms) > 0;
  }
  /// One byte, without blocking the test on a server that has gone: false once it is refused.
  bool send_byte(char b) { return ::send(fd_, &b, 1, MSG_NOSIGNAL) == 1; }

 private:
  int fd_ = -1;
  bool ok_ = false;
  std::string in_;
};

struct Frame {
  bool fin = true;
  int rsv = 0;  // the three reserved bits, 0..7
  int opcode = 0;
  std::string payload;
};

std::string encode(const Frame& f, bool mask = true, std::optional<uint64_t> forced_len = std::nullopt) {
  std::string out;
  out.push_back(static_cast<char>((f.fin ? 0x80 : 0) | ((f.rsv & 7) << 4) | (f.opcode & 0xF)));
  const uint64_t len = forced_len.value_or(f.payload.size());
  const char m = mask ? static_cast<char>(0x80) : 0;
  if (len < 126) {
    out.push_back(static_cast<char>(m | static_cast<char>(len)));
  } else if (len <= 0xFFFF) {
    out.push_back(static_cast<char>(m | 126));
    out.push_back(static_cast<char>(len >> 8));
    out.push_back(static_cast<char>(len & 0xFF));
  } else {
    out.push_back(static_cast<char>(m | 127));
    for (int i = 7; i >= 0; --i) out.push_back(static_cast<char>((len >> (8 * i)) & 0xFF));
  }
  const unsigned char key[4] = {0x37, 0xfa, 0x21, 0x3d};
  if (mask) out.append(reinterpret_cast<const char*>(key), 4);
  for (std::size_t i = 0; i < f.payload.size(); ++i)
    out.push_back(mask ? static_cast<char>(f.payload[i] ^ key[i % 4]) : f.payload[i]);
  return out;
}

/// Reads one frame from the server (servers never mask); nullopt on timeout or close.
std::optional<Frame> read_frame(Conn& c) {
  if (!c.fill(2)) return std::nullopt;
  const auto b0 = static_cast<unsigned char>(c.in()[0]), b1 = static_cast<unsigned char>(c.in()[1]);
  uint64_t len = b1 & 0x7F;
  std::size_t hdr = 2;
  if (len == 126) {
    if (!c.fill(4)) return std::nullopt;
    len = (static_cast<unsigned char>(c.in()[2]) << 8) | static_cast<unsigned char>(c.in()[3]);
    hdr = 4;
  } else if (len == 127) {
    if (!c.fill(10)) return std::nullopt;
    len = 0;
    for (int i = 0; i < 8; ++i) len = (len << 8) | static_cast<unsigned char>(c.in()[2 + i]);
    hdr = 10;
  }
  if (b1 & 0x80) return std::nullopt;  // a masked server frame is itself a violation
  if (!c.fill(hdr + len)) return std::nullopt;
  Frame f;
  f.fin = b0 & 0x80;
  f.rsv = (b0 >> 4) & 7;
  f.opcode = b0 & 0xF;
  f.payload = c.in().substr(hdr, len);
  c.in().erase(0, hdr + len);
  return f;
}

/// Sends the opening handshake; returns the response head.
std::string handshake(Conn& c, const std::string& extra_headers = "", const std::string& method = "GET",
                      const std::string& key = "dGhlIHNhbXBsZSBub25jZQ==", const std::string& version = "13",
                      const std::string& target = "/ws") {
  std::string req = method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(g_port) +
                    "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n";
  if (!key.empty()) req += "Sec-WebSocket-Key: " + key + "\r\n";
  if (!version.empty()) req += "Sec-WebSocket-Version: " + version + "\r\n";
  req += extra_headers + "\r\n";
  c.send(req);
  std::string head;
  while (head.find("\r\n\r\n") == std::string::npos) {
    if (!c.fill(c.in().size() + 1)) break;
    head = c.in();
  }
  const std::size_t end = head.find("\r\n\r\n");
  if (end != std::string::npos) c.in().erase(0, end + 4);
  return head.substr(0, end);
}

/// An open session with the hello and history read.
bool open_session(Conn& c) {
  const std::string head = handshake(c);
  if (head.rfind("HTTP/1.1 101", 0) != 0) return false;
  auto hello = read_frame(c);
  auto history = read_frame(c);
  return hello && history && hello->opcode == 1 && hello->payload.find("\"hello\"") != std::string::npos;
}

/// The opening handshake on `target` (offering a Foxglove subprotocol on /foxglove); true on 101.
bool open_endpoint(Conn& c, const std::string& target) {
  const std::string extra = target == "/ws" ? "" : "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n";
  return handshake(c, extra, "GET", "dGhlIHNhbXBsZSBub25jZQ==", "13", target).rfind("HTTP/1.1 101", 0) == 0;
}

/// Reads frames until a close frame (returns its code, 1005 for none given, -1 if the
/// connection ended without one). Text frames in between are ignored.
int close_code(Conn& c) {
  for (int i = 0; i < 400; ++i) {
    auto f = read_frame(c);
    if (!f) return -1;
    if (f->opcode == 8) return f->payload.size() >= 2 ? (static_cast<unsigned char>(f->payload[0]) << 8) | static_cast<unsigned char>(f->payload[1]) : 1005;
  }
  return -1;
}

/// Whether the server ends the connection in order (end of stream, no reset) within `limit`;
/// whatever else comes is dropped.
bool closed_by_server(Conn& c, std::chrono::seconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    char buf[4096];
    const ssize_t n = c.recv_some(buf, sizeof buf);
    if (n == 0) return true;
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) return false;  // a reset is no orderly close
  }
  return false;
}

/// Sends `bytes` one at a time, 200 ms apart, keeping what the server sends in c.in(), until the
/// connection is gone (a byte refused, or a reset) or `limit` passes; returns whether it went.
/// The server's end of stream is not the end: it may have stopped sending and still read.
bool trickle_until_closed(Conn& c, const std::string& bytes, std::chrono::seconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  bool eof = false;
  for (std::size_t i = 0; std::chrono::steady_clock::now() < end; ++i) {
    if (!c.send_byte(bytes[i % bytes.size()])) return true;
    if (eof) {
      ::poll(nullptr, 0, 200);
      continue;
    }
    if (!c.readable(200)) continue;
    char buf[4096];
    const ssize_t n = c.recv_some(buf, sizeof buf);
    if (n == 0) eof = true;
    else if (n > 0) c.in().append(buf, static_cast<std::size_t>(n));
    else if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) return true;
  }
  return false;
}

/// The next text frame that is not a stream batch or an event (an ack or error answer).
std::optional<std::string> next_answer(Conn& c) {
  for (int i = 0; i < 400; ++i) {
    auto f = read_frame(c);
    if (!f) return std::nullopt;
    if (f->opcode == 8) return std::nullopt;
    if (f->opcode == 1 && (f->payload.find("\"type\":\"ack\"") != std::string::npos ||
                           f->payload.find("\"type\":\"error\"") != std::string::npos))
      return f->payload;
  }
  return std::nullopt;
}

const std::string kCommand = R"({"type":"command","id":"k","op":"control","action":"pause"})";

struct Case {
  const char* id;
  const char* what;
  std::function<bool()> run;
};

std::string close_payload(int code, const std::string& reason = "") {
  std::string p;
  p.push_back(static_cast<char>(code >> 8));
  p.push_back(static_cast<char>(code & 0xFF));
  return p + reason;
}

bool expect_close(const Frame& f, int code, bool mask = true) {
  Conn c;
  if (!open_session(c)) return false;
  c.send(encode(f, mask));
  return close_code(c) == code;
}

std::vector<Case> cases() {
  std::vector<Case> v;
  // 1 Opening handshake (RFC 6455 section 4).
  v.push_back({"1.1", "handshake: 101 with the right Sec-WebSocket-Accept", [] {
                 Conn c;
                 const std::string head = handshake(c);
                 return head.rfind("HTTP/1.1 101", 0) == 0 &&
                        head.find("s3pPLMBiTxaQ9kYGzzhZRbK+xOo=") != std::string::npos;  // RFC 6455 1.3 example
               }});
  v.push_back({"1.2", "handshake without Sec-WebSocket-Key is refused", [] {
                 Conn c;
                 return handshake(c, "", "GET", "").rfind("HTTP/1.1 400", 0) == 0;
               }});
  v.push_back({"1.3", "handshake with version 8 is refused with 426 naming 13", [] {
                 Conn c;
                 const std::string head = handshake(c, "", "GET", "dGhlIHNhbXBsZSBub25jZQ==", "8");
                 return head.rfind("HTTP/1.1 426", 0) == 0 && head.find("13") != std::string::npos;
               }});
  v.push_back({"1.4", "upgrade with POST is refused", [] {
                 Conn c;
                 const std::string head = handshake(c, "Content-Length: 0\r\n", "POST");
                 return head.rfind("HTTP/1.1 4", 0) == 0;
               }});
  v.push_back({"1.5", "plain GET /ws without Upgrade is refused", [] {
                 Conn c;
                 c.send("GET /ws HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(g_port) + "\r\nConnection: close\r\n\r\n");
                 c.fill(12);
                 return c.in().rfind("HTTP/1.1 400", 0) == 0;
               }});
  v.push_back({"1.6", "a foreign Origin is refused with 403", [] {
                 Conn c;
                 return handshake(c, "Origin: http://evil.example\r\n").rfind("HTTP/1.1 403", 0) == 0;
               }});
  v.push_back({"1.7", "a foreign Host is refused with 403 (DNS rebinding)", [] {
                 Conn c;
                 c.send("GET /ws HTTP/1.1\r\nHost: rebind.example:" + std::to_string(g_port) +
                        "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                        "Sec-WebSocket-Version: 13\r\n\r\n");
                 c.fill(12);
                 return c.in().rfind("HTTP/1.1 403", 0) == 0;
               }});
  // 2 Framing.
  v.push_back({"2.1", "a masked text frame with a command gets an answer", [] {
                 Conn c;
                 if (!open_session(c)) return false;
                 c.send(encode({true, 0, 1, kCommand}));
                 auto a = next_answer(c);
                 return a && a->find("\"ack\"") != std::string::npos;
               }});
  v.push_back({"2.2", "an unmasked client frame closes with 1002", [] { return expect_close({true, 0, 1, kCommand}, 1002, false); }});
  v.push_back({"2.3", "16-bit payload length (300 bytes) is read", [] {
                 Conn c;
                 if (!open_session(c)) return false;
                 c.send(encode({true, 0, 1, kCommand + std::string(300 - kCommand.size(), ' ')}));
                 auto a = next_answer(c);
                 return a && a->find("\"ack\"") != std::string::npos;
               }});
  v.push_back({"2.4", "64-bit payload length (70000 bytes) is read", [] {
                 Conn c;
                 if (!open_session(c)) return false;
                 c.send(encode({true, 0, 1, kCommand + std::string(70000, ' ')}));
                 auto a = next_answer(c);
                 return a && a->find("\"ack\"") != std::string::npos;
               }});
  v.push_back({"2.5", "a 64-bit length with the top bit set closes with 1002", [] {
                 Conn c;
                 if (!open_session(c)) return false;
                 Frame f{true, 0, 1, "x"};
                 std::string bytes = encode(f, true, uint64_t{1} << 63);
                 c.send(bytes);
                 const int code = close_code(c);
                 return code == 1002 || code == 1009;
               }});
  v.push_back({"2.6", "an empty text frame is answered (malformed JSON), the session stays", [] {
                 Conn c;
                 if (!open_session(c)) return false;
                 c.send(encode({true, 0, 1, ""}));
                 auto a = next_answer(c);
                 c.send(encode({true, 0, 1, kCommand}));
                 auto b = next_answer(c);
                 return a && a->find("\"error\"") != std::string::npos && b && b->find("\"ack\"") != std::string::npos;
               }});
  v.push_back({"2.7", "a binary frame is answered with an error, the session stays", [] {
                 Conn c;
                 if (!open_session(c)) return false;
                 c.send(encode({true, 0, 2, std::string("\x00\x01\x02", 3)}));
                 auto a = next_answer(c);
                 c.send(encode({true, 0, 1, kCommand}));
                 auto b = next_answer(c);
                 return a && a->find("text frames") != std::string::npos && b && b->find("\"ack\"") != std::string::npos;
               }});
  // 3 Reserved bits.
  int n = 0;
  for (int rsv : {4, 2, 1, 7}) {
    v.push_back({id("3." + std::to_string(++n)), "a reserved bit without a negotiated extension closes with 1002",
                 [rsv] { return expect_close({true, rsv, 1, kCommand}, 1002); }});
  }
  // 4 Opcodes.
  n = 0;
  for (int op : {3, 4, 5, 6, 7, 11, 12, 13, 14, 15}) {
    v.push_back({id("4." + std::to_string(++n)), "a reserved opcode closes with 1002", [op] { return expect_close({true, 0, op, "x"}, 1002); }});
  }
  // 5 Fragmentation.
  v.push_back({"5.1", "a text message in three fragments is assembled", [] {
                 Conn c;
                 if (!open_session(c)) return false;
                 c.send(encode({false, 0, 1, kCommand.substr(0, 10)}) + encode({false, 0, 0, kCommand.substr(10, 20)}) +
                        encode({true, 0, 0, kCommand.substr(30)}));
                 auto a = next_answer(c);
                 return a && a->find("\"ack\"") != std::string::npos;
               }});
  v.push_back({"5.2", "a ping between fragments is answered and the message still assembled", [] {
                 Conn c;
                 if (!open_session(c)) return false;
                 c.send(encode({false, 0, 1, kCommand.substr(0, 20)}) + encode({true, 0, 9, "mid"}) +
                        encode({true, 0, 0, kCommand.substr(20)}));
                 bool pong = false;
                 for (int i = 0; i < 200; ++i) {
                   auto f = read_frame(c);
                   if (!f) return false;
                   if (f->opcode == 10 && f->payload == "mid") pong = true;
                   if (f->opcode == 1 && f->payload.find("\"ack\"") != std::string::npos) return pong;
                 }
                 return false;
               }});
  v.push_back({"5.3", "a continuation frame with nothing to continue closes with 1002",
               [] { return expect_close({true, 0, 0, "x"}, 1002); }});
  v.push_back({"5.4", "a new text frame inside a fragmented message closes with 1002", [] {
                 Conn c;
                 if (!open_session(c)) return false;
                 c.send(encode({false, 0, 1, "{\"a\":"}) + encode({true, 0, 1, "1}"}));
                 return close_code(c) == 1002;
               }});
  v.push_back({"5.5", "a fragmented ping closes with 1002", [] { return expect_close({false, 0, 9, "x"}, 1002); }});
  // 6 Ping and pong.
  v.push_back({"6.1", "a ping is answered with a pong carrying its payload", [] {
                 Conn c;
                 if (!open_session(c)) return false;
                 c.send(encode({true, 0, 9, "hello?"}));
                 for (int i = 0; i < 200; ++i) {
                   auto f = read_frame(c);
                   if (!f) return false;
                   if (f->opcode == 10) return f->payload == "hello?";
                 }
                 return false;
               }});
  v.push_back({"6.2", "a ping of 125 bytes (the maximum) is answered", [] {
                 Conn c;
                 if (!open_session(c)) return false;
                 const std::string p(125, 'p');
                 c.send(encode({true, 0, 9, p}));
                 for (int i = 0; i < 200; ++i) {
                   auto f = read_frame(c);
                   if (!f) return false;
                   if (f->opcode == 10) return f->payload == p;
                 }
                 return false;
               }});
  v.push_back({"6.3", "a ping of 126 bytes closes with 1002", [] { return expect_close({true, 0, 9, std::string(126, 'p')}, 1002); }});
  v.push_back({"6.4", "an unsolicited pong is ignored", [] {
                 Conn c;
                 if (!open_session(c)) return false;
                 c.send(encode({true, 0, 10, "unasked"}) + encode({true, 0, 1, kCommand}));
                 auto a = next_answer(c);
                 return a && a->find("\"ack\"") != std::string::npos;
               }});
  // 7 Closing handshake.
  v.push_back({"7.1", "close 1000 is echoed", [] { return expect_close({true, 0, 8, close_payload(1000, "bye")}, 1000); }});
  v.push_back({"7.2", "close without a code is answered", [] {
                 Conn c;
                 if (!open_session(c)) return false;
                 c.send(encode({true, 0, 8, ""}));
                 const int code = close_code(c);
                 return code == 1005 || code == 1000;
               }});
  v.push_back({"7.3", "a 1-byte close payload closes with 1002", [] { return expect_close({true, 0, 8, "x"}, 1002); }});
  n = 3;
  for (int code : {0, 999, 1004, 1005, 1006, 1015, 1016, 2999}) {
    v.push_back({id("7." + std::to_string(++n)), "a close with an invalid code closes with 1002",
                 [code] { return expect_close({true, 0, 8, close_payload(code)}, 1002); }});
  }
  for (int code : {1001, 1002, 1003, 1007, 1008, 1009, 1010, 1011, 3000, 4999}) {
    v.push_back({id("7." + std::to_string(++n)), "a close with a valid code is answered with a close",
                 [code] {
                   Conn c;
                   if (!open_session(c)) return false;
                   c.send(encode({true, 0, 8, close_payload(code)}));
                   return close_code(c) > 0;
                 }});
  }
  v.push_back({id("7." + std::to_string(++n)), "a close reason that is not UTF-8 closes with 1007 or 1002", [] {
                 Conn c;
                 if (!open_session(c)) return false;
                 c.send(encode({true, 0, 8, close_payload(1000, "\xff\xfe")}));
                 const int code = close_code(c);
                 return code == 1007 || code == 1002;
               }});
  v.push_back({id("7." + std::to_string(++n)), "frames after a close are ignored", [] {
                 Conn c;
                 if (!open_session(c)) return false;
                 c.send(encode({true, 0, 8, close_payload(1000)}) + encode({true, 0, 1, kCommand}));
                 return close_code(c) == 1000 && !next_answer(c);
               }});
  // 8 UTF-8 in text frames.
  const char* bad_utf8[] = {"\xc3\x28", "\xa0\xa1", "\xe2\x28\xa1", "\xf0\x28\x8c\xbc", "\xed\xa0\x80", "\xf8\xa1\xa1\xa1\xa1",
                            "\xc0\xaf", "\xf4\x90\x80\x80"};
  n = 0;
  for (const char* s : bad_utf8) {
    const std::string payload = std::string("{\"x\":\"") + s + "\"}";
    v.push_back({id("8." + std::to_string(++n)), "invalid UTF-8 in a text frame closes with 1007",
                 [payload] { return expect_close({true, 0, 1, payload}, 1007); }});
  }
  v.push_back({"8.9", "invalid UTF-8 split across fragments closes with 1007", [] {
                 Conn c;
                 if (!open_session(c)) return false;
                 c.send(encode({false, 0, 1, "{\"x\":\"\xe2"}) + encode({true, 0, 0, "\x28\xa1\"}"}));
                 return close_code(c) == 1007;
               }});
  v.push_back({"8.10", "valid multi-byte UTF-8 is accepted", [] {
                 Conn c;
                 if (!open_session(c)) return false;
                 c.send(encode({true, 0, 1, R"({"type":"command","id":"κλ€𝄞","op":"control","action":"pause"})"}));
                 auto a = next_answer(c);
                 return a && a->find("\"ack\"") != std::string::npos;
               }});
  // 9 Limits.
  v.push_back({"9.1", "a message over the server's limit closes with 1009", [] {
                 return expect_close({true, 0, 1, std::string(2 << 20, ' ')}, 1009);
               }});
  v.push_back({"9.2", "a message over the limit in fragments closes with 1009", [] {
                 Conn c;
                 if (!open_session(c)) return false;
                 const std::string part(600 * 1024, ' ');
                 c.send(encode({false, 0, 1, part}) + encode({false, 0, 0, part}) + encode({true, 0, 0, part}));
                 return close_code(c) == 1009;
               }});
  // The limit holds at the frame header, on both endpoints: a frame declaring 2^40 bytes and
  // carrying 10 gets the 1009 and the end of the connection with nothing more sent. A server
  // that only counted what arrived would wait for the rest, as long as the client trickles it.
  n = 2;
  for (const std::string target : {"/ws", "/foxglove"}) {
    v.push_back({id("9." + std::to_string(++n)), id("a frame declaring 2^40 bytes closes with 1009 at its header, " + target),
                 [target] {
                   Conn c;
                   if (!open_endpoint(c, target)) return false;
                   c.send(encode({true, 0, 1, "0123456789"}, true, uint64_t{1} << 40));
                   return close_code(c) == 1009 && closed_by_server(c, std::chrono::seconds(30));
                 }});
  }
  // The same frame trickled, a byte every 200 ms from its first header byte on, its payload
  // without end: the 1009 comes once the header is complete, and the server ends the connection
  // (after its closing timeout: its end of stream alone is not enough) although the client never
  // stops writing. A server that waited for the payload would hold the connection for as long as
  // the client kept trickling.
  for (const std::string target : {"/ws", "/foxglove"}) {
    v.push_back({id("9." + std::to_string(++n)), id("a frame declaring 2^40 bytes, trickled, closes with 1009 and ends, " + target),
                 [target] {
                   Conn c;
                   if (!open_endpoint(c, target)) return false;
                   const std::string frame = encode({true, 0, 1, std::string(4096, 'x')}, true, uint64_t{1} << 40);
                   if (!trickle_until_closed(c, frame, std::chrono::seconds(60))) return false;
                   return close_code(c) == 1009;
                 }});
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  const bool expect_arg = argc == 4 && std::strcmp(argv[2], "--expect-fail") == 0;
  if (argc != 2 && !expect_arg) {
    std::fprintf(stderr, "usage: ws_conformance PORT [--expect-fail ID,ID,...]\n");
    return 2;
  }
  g_port = std::atoi(argv[1]);
  const std::vector<Case> all = cases();
  std::set<std::string> expected;
  if (expect_arg) {
    std::stringstream list(argv[3]);
    for (std::string item; std::getline(list, item, ',');) {
      bool known = false;
      for (const Case& c : all) known |= item == c.id;
      if (!known) {
        std::fprintf(stderr, "ws_conformance: --expect-fail: no case %s\n", item.c_str());
        return 2;
      }
      expected.insert(item);
    }
  }
  int passed = 0, total = 0;
  std::set<std::string> failed;
  for (const Case& c : all) {
    const bool ok = c.run();
    ++total;
    passed += ok;
    if (!ok) failed.insert(c.id);
    const char* verdict = ok ? (expected.count(c.id) ? "pass (expected to fail)" : "pass")
                             : (expected.count(c.id) ? "FAIL (expected)" : "FAIL");
    std::printf("%-5s %s  %s\n", c.id, verdict, c.what);
  }
  std::printf("Autobahn-style %d/%d passed\n", passed, total);
  if (failed == expected) {
    if (!expected.empty()) std::printf("exactly the %zu expected cases failed\n", expected.size());
    return 0;
  }
  std::printf("expected to fail:");
  for (const std::string& e : expected) std::printf(" %s", e.c_str());
  std::printf("%s; failed:", expected.empty() ? " none" : "");
  for (const std::string& f : failed) std::printf(" %s", f.c_str());
  std::printf("%s\n", failed.empty() ? " none" : "");
  return 1;
}
