#include "cli/serve.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "tactigrasp/core/error.hpp"

namespace tg::cli {
namespace {

namespace fs = std::filesystem;
using Snapshot = std::map<std::string, std::tuple<std::uintmax_t, fs::file_time_type>>;

Snapshot look(const std::string& watch, const fs::path& page) {
  Snapshot s;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(watch, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_regular_file(ec) || fs::equivalent(it->path(), page, ec)) continue;
    s[it->path().string()] = {it->file_size(ec), it->last_write_time(ec)};
  }
  return s;
}

void send_all(int fd, const std::string& s) {
  for (std::size_t done = 0; done < s.size();) {
    const ssize_t w = ::send(fd, s.data() + done, s.size() - done, MSG_NOSIGNAL);
    if (w <= 0) return;
    done += static_cast<std::size_t>(w);
  }
}

void answer(int fd, const std::string& page, long version) {
  char buf[2048];
  const ssize_t n = ::recv(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return;
  buf[n] = '\0';
  std::istringstream request(buf);
  std::string method, target;
  request >> method >> target;
  std::string status = "200 OK", type = "text/plain; charset=utf-8", body;
  if (method != "GET") {
    status = "405 Method Not Allowed";
  } else if (target == "/" || target == "/index.html") {
    std::ifstream in(page, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    body = s.str();
    type = "text/html; charset=utf-8";
  } else if (target == "/version") {
    body = std::to_string(version);
  } else {
    status = "404 Not Found";
  }
  send_all(fd, "HTTP/1.1 " + status + "\r\nContent-Type: " + type + "\r\nContent-Length: " + std::to_string(body.size()) +
                   "\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n" + body);
}

}  // namespace

void serve_page(const std::string& page, int port, const std::string& watch, const std::function<void()>& rebuild) {
  if (port < 1 || port > 65535) throw Error("--serve: expected a port in 1..65535, got " + std::to_string(port));
  if (!fs::is_directory(watch)) throw Error("--watch: " + watch + " is not a folder");
  const int server = ::socket(AF_INET, SOCK_STREAM, 0);
  if (server < 0) throw Error("--serve: cannot open a socket");
  const int yes = 1;
  ::setsockopt(server, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // this machine only
  if (::bind(server, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0 || ::listen(server, 16) != 0) {
    ::close(server);
    throw Error("--serve: cannot listen on 127.0.0.1:" + std::to_string(port) + " (" + std::strerror(errno) + ")");
  }
  const fs::path page_path = fs::absolute(page);
  long version = 1;
  Snapshot last = look(watch, page_path);
  std::printf("serving http://127.0.0.1:%d/ (watching %s; Ctrl-C stops)\n", port, watch.c_str());
  std::fflush(stdout);
  auto next_look = std::chrono::steady_clock::now();
  while (true) {
    pollfd p{server, POLLIN, 0};
    if (::poll(&p, 1, 200) > 0 && (p.revents & POLLIN)) {
      const int client = ::accept(server, nullptr, nullptr);
      if (client >= 0) {
        answer(client, page, version);
        ::close(client);
      }
    }
    if (std::chrono::steady_clock::now() < next_look) continue;
    next_look = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
    Snapshot now = look(watch, page_path);
    if (now == last) continue;
    last = std::move(now);
    try {
      rebuild();
      ++version;
      std::printf("rebuilt %s (version %ld)\n", page.c_str(), version);
    } catch (const Error& e) {
      std::fprintf(stderr, "warning: rebuilding %s: %s\n", page.c_str(), e.what());
    }
    std::fflush(stdout);
  }
}

}  // namespace tg::cli
