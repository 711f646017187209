// rameno view OUTDIR [--compare OUTDIR_B] [--serve]: the motion of a solve as one self-contained web page (viewer/).
#include <arpa/inet.h>
#include <fmt/format.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "command.hpp"
#include "rameno/io/result.hpp"
#include "rameno/pipeline/viewer_page.hpp"

namespace rameno::cli {
namespace {

namespace fs = std::filesystem;

constexpr const char* kTemplate = "view.template.html";

struct ViewArgs {
  std::string outdir;
  std::string compare;
  bool serve = false;
  int port = 8765;
};

// The page template built from viewer/ (npm ci + esbuild, at build time): $RAMENO_VIEWER_DIR, the
// installed share/rameno/viewer, or this build's viewer output.
std::string find_template() {
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("RAMENO_VIEWER_DIR"); env && *env) candidates.emplace_back(fs::path(env) / kTemplate);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "share" / "rameno" / "viewer" / kTemplate);
#ifdef RAMENO_VIEWER_BUILD_DIR
  candidates.push_back(fs::path(RAMENO_VIEWER_BUILD_DIR) / kTemplate);
#endif
  for (const auto& c : candidates)
    if (fs::exists(c, ec)) return c.string();
  throw Failure("the viewer page template (" + std::string(kTemplate) +
                ") was not built: it needs Node.js and npm at build time (see docs/VIEWER.md); "
                "or point RAMENO_VIEWER_DIR at a folder holding it");
}

bool send_all(int fd, const std::string& s) {
  std::size_t done = 0;
  while (done < s.size()) {
    const ssize_t k = ::send(fd, s.data() + done, s.size() - done, MSG_NOSIGNAL);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    done += static_cast<std::size_t>(k);
  }
  return true;
}

// A minimal HTTP/1.0 server for one page on the loopback interface only; runs until killed.
[[noreturn]] void serve(const std::string& page, int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw Failure(std::string("cannot open a socket: ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(fd, 16) != 0)
    throw Failure(fmt::format("cannot listen on 127.0.0.1:{}: {} (try another --port, or 0 for any free one)", port,
                              std::strerror(errno)));
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  std::cout << fmt::format("serving http://127.0.0.1:{}/ (Ctrl-C to stop)", ntohs(addr.sin_port)) << std::endl;
  for (;;) {
    const int c = ::accept(fd, nullptr, nullptr);
    if (c < 0) {
      if (errno == EINTR) continue;
      throw Failure(std::string("accept failed: ") + std::strerror(errno));
    }
    timeval tv{5, 0};
    ::setsockopt(c, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    std::string request;
    char buf[2048];
    while (request.find("\r\n\r\n") == std::string::npos && request.size() < 16384) {
      const ssize_t k = ::recv(c, buf, sizeof buf, 0);
      if (k <= 0) break;
      request.append(buf, static_cast<std::size_t>(k));
    }
    const std::size_t sp1 = request.find(' '), sp2 = request.find(' ', sp1 == std::string::npos ? 0 : sp1 + 1);
    const std::string method = request.substr(0, sp1 == std::string::npos ? 0 : sp1);
    const std::string target = sp1 == std::string::npos || sp2 == std::string::npos ? "" : request.substr(sp1 + 1, sp2 - sp1 - 1);
    std::string status = "200 OK", type = "text/html; charset=utf-8", body = page;
    if (method != "GET" && method != "HEAD") {
      status = "405 Method Not Allowed";
      type = "text/plain; charset=utf-8";
      body = "only GET\n";
    } else if (target != "/" && target != "/view.html" && !target.starts_with("/?")) {
      status = "404 Not Found";
      type = "text/plain; charset=utf-8";
      body = "rameno view serves one page: /\n";
    }
    std::string head = fmt::format("HTTP/1.0 {}\r\nContent-Type: {}\r\nContent-Length: {}\r\nCache-Control: no-store\r\n"
                                   "Connection: close\r\n\r\n",
                                   status, type, body.size());
    if (send_all(c, head) && method != "HEAD") send_all(c, body);
    ::close(c);
  }
}

void run(const ViewArgs& a) {
  if (a.port < 0 || a.port > 65535) throw UsageError("--port must be between 0 and 65535");
  auto page = pipeline::make_viewer_page(a.outdir, find_template(), a.compare);
  if (!page.ok()) throw_error(page.error());
  const std::string out = (fs::path(a.outdir) / "view.html").string();
  std::vector<std::string> inputs{pipeline::viewer_motion_path(a.outdir)};
  if (!a.compare.empty()) inputs.push_back(pipeline::viewer_motion_path(a.compare));
  if (auto e = io::write_file_atomic(out, *page, inputs); !e) throw_error(e.error());
  std::cout << fmt::format("wrote {} ({:.0f} KiB): open it in a web browser; it works offline\n", out,
                           static_cast<double>(page->size()) / 1024.0);
  std::cout.flush();
  if (a.serve) serve(*page, a.port);
}

const bool view_registered = register_command(Command{
    "view", "Write OUTDIR/view.html, a self-contained web page of a solve: skeleton, markers, scapula, plots",
    [](CLI::App& sub) -> std::function<void()> {
      auto a = std::make_shared<ViewArgs>();
      sub.add_option("OUTDIR", a->outdir, "Output folder of rameno solve … --format …,json (holds motion.json)")->required();
      sub.add_option("--compare", a->compare,
                     "Another solve's output folder (with motion.json) to overlay: its curves dashed, its skeleton "
                     "ghosted, frames matched by number");
      sub.add_flag("--serve", a->serve, "Also serve the page on http://127.0.0.1:PORT/ until stopped (Ctrl-C)");
      sub.add_option("--port", a->port, "Port for --serve on the loopback interface; 0 picks a free one")->capture_default_str();
      return [a] { run(*a); };
    }});

}  // namespace
}  // namespace rameno::cli
