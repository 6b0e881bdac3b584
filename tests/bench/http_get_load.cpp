// A keep-alive HTTP/1.1 GET load for machines without wrk (tests/bench/rest_compare.sh uses wrk,
// from .ci/apt-packages group bench): 2 threads, each 16 connections with one request in flight,
// for SECONDS; prints "REQ_PER_S NON_200". Counts an answer when its Content-Length bytes are in.
//   http_get_load PORT PATH SECONDS
#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/epoll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

std::atomic<long> g_answers{0}, g_not_ok{0};
std::atomic<bool> g_stop{false};

void load(int port, const std::string& request, int connections) {
  const int ep = ::epoll_create1(0);
  std::vector<int> fds(static_cast<std::size_t>(connections));
  std::vector<std::string> in(fds.size());
  for (std::size_t i = 0; i < fds.size(); ++i) {
    fds[i] = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fds[i], reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("cannot connect");
    int one = 1;
    ::setsockopt(fds[i], IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    epoll_event ev{};
    ev.events = EPOLLIN;
    ev.data.u64 = i;
    ::epoll_ctl(ep, EPOLL_CTL_ADD, fds[i], &ev);
    ::send(fds[i], request.data(), request.size(), MSG_NOSIGNAL);
  }
  long answers = 0, not_ok = 0;
  std::vector<char> buf(65536);
  epoll_event events[64];
  while (!g_stop.load(std::memory_order_relaxed)) {
    const int n = ::epoll_wait(ep, events, 64, 100);
    for (int e = 0; e < n; ++e) {
      const std::size_t i = events[e].data.u64;
      const ssize_t got = ::recv(fds[i], buf.data(), buf.size(), 0);
      if (got <= 0) throw std::runtime_error("the server closed a connection");
      std::string& s = in[i];
      s.append(buf.data(), static_cast<std::size_t>(got));
      for (;;) {
        const std::size_t head = s.find("\r\n\r\n");
        if (head == std::string::npos) break;
        const std::size_t at = s.find("Content-Length: ");
        if (at == std::string::npos || at > head) throw std::runtime_error("an answer without Content-Length");
        const std::size_t end = head + 4 + std::strtoul(s.c_str() + at + 16, nullptr, 10);
        if (s.size() < end) break;
        not_ok += s.compare(9, 3, "200") != 0;
        ++answers;
        s.erase(0, end);
        ::send(fds[i], request.data(), request.size(), MSG_NOSIGNAL);
      }
    }
  }
  for (int fd : fds) ::close(fd);
  ::close(ep);
  g_answers += answers;
  g_not_ok += not_ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: http_get_load PORT PATH SECONDS\n");
    return 2;
  }
  const int port = std::atoi(argv[1]);
  const std::string request = std::string("GET ") + argv[2] + " HTTP/1.1\r\nHost: 127.0.0.1:" + argv[1] + "\r\n\r\n";
  const std::chrono::duration<double> seconds(std::atof(argv[3]));
  std::atomic<bool> failed{false};
  std::vector<std::thread> threads;
  const auto start = std::chrono::steady_clock::now();
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&] {
      try {
        load(port, request, 16);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "http_get_load: %s\n", e.what());
        failed = true;
        g_stop = true;
      }
    });
  std::this_thread::sleep_for(seconds);
  g_stop = true;
  for (std::thread& t : threads) t.join();
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%.0f %ld\n", static_cast<double>(g_answers.load()) / elapsed, g_not_ok.load());
  return failed ? 1 : 0;
}
