// bench_dashboard: what `dofbox dashboard` delivers to a page on the simulated bench,
// per dialect: samples per second per module that reach a WebSocket client (this
// program, in the page's place), and the server process's CPU share (user + system time
// from /proc/PID/stat over the wall time; it includes the simulated bench's thread, which
// a real bench does not have).
//
//   bench_dashboard [--seconds 5] [--rate 100] [--dialects checked,usb-iss,usb-i2c]
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <utility>  // before Asio: Boost 1.74 awaitable.hpp uses std::exchange
#include <vector>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

extern char** environ;

namespace {

namespace beast = boost::beast;
namespace net = boost::asio;
using tcp = net::ip::tcp;

/// utime + stime of a process [s].
double cpu_seconds(pid_t pid) {
  std::ifstream in(fmt::format("/proc/{}/stat", pid));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Fields after the command name (which may hold spaces) start after the last ')'.
  std::istringstream rest(text.substr(text.rfind(')') + 2));
  std::vector<std::string> f;
  for (std::string s; rest >> s;) f.push_back(s);
  // state is field 3 of stat: f[0]; utime and stime are fields 14 and 15: f[11], f[12].
  const double ticks = static_cast<double>(::sysconf(_SC_CLK_TCK));
  return (std::stod(f.at(11)) + std::stod(f.at(12))) / ticks;
}

struct Run {
  double per_module_hz{};
  double all_hz{};
  double cpu_share{};
  double cpu_s{};
  std::size_t modules{};
  double seconds{};
};

Run measure(const std::filesystem::path& dofbox, const std::string& dialect, double seconds, double rate) {
  const auto out = std::filesystem::temp_directory_path() / fmt::format("bench-dashboard-{}.out", ::getpid());
  std::vector<std::string> args{dofbox.string(), "--dialect", dialect, "dashboard", "--http-port", "0",
                                "--rate", fmt::format("{}", rate)};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&files, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], &files, nullptr, argv.data(), environ) != 0) {
    throw std::runtime_error("cannot start " + dofbox.string());
  }
  posix_spawn_file_actions_destroy(&files);
  std::string port;
  bool ready = false;
  for (int i = 0; i < 600 && !ready; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::ifstream in(out);
    for (std::string line; std::getline(in, line);) {
      const auto at = line.find("http://127.0.0.1:");
      if (at != std::string::npos) port = line.substr(at + 17, line.find('/', at + 17) - at - 17);
      if (line.find(" modules:") != std::string::npos) ready = true;
    }
  }
  if (!ready) {
    ::kill(pid, SIGKILL);
    throw std::runtime_error("the dashboard did not start (no URL and modules in its output)");
  }
  net::io_context io;
  beast::websocket::stream<tcp::socket> ws(io);
  ws.next_layer().connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), static_cast<unsigned short>(std::stoi(port))));
  ws.handshake("127.0.0.1:" + port, "/ws");
  beast::flat_buffer buffer;
  std::size_t samples = 0, modules = 0;
  bool counting = false;
  double cpu0 = 0.0;
  auto t0 = std::chrono::steady_clock::now();
  // The first second is the start (scan, first refresh): not counted.
  const auto start = std::chrono::steady_clock::now();
  while (true) {
    buffer.clear();
    ws.read(buffer);
    const auto now = std::chrono::steady_clock::now();
    if (!counting && now - start > std::chrono::seconds(1)) {
      counting = true;
      cpu0 = cpu_seconds(pid);
      t0 = now;
    }
    if (counting && std::chrono::duration<double>(now - t0).count() >= seconds) break;
    const auto j = nlohmann::json::parse(beast::buffers_to_string(buffer.data()));
    if (j["type"] == "samples" && counting) {
      samples += j["t"].size();
      modules = j["modules"].size();
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = cpu_seconds(pid) - cpu0;
  beast::error_code ignored;
  ws.next_layer().close(ignored);
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  std::filesystem::remove(out);
  Run r;
  r.modules = modules;
  r.seconds = wall;
  r.per_module_hz = static_cast<double>(samples) / wall;
  r.all_hz = r.per_module_hz * static_cast<double>(modules);
  r.cpu_s = cpu;
  r.cpu_share = cpu / wall;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_dashboard: samples/s a page receives from `dofbox dashboard` and the server's CPU share"};
  double seconds = 5.0;
  double rate = 100.0;
  std::vector<std::string> dialects{"checked", "usb-iss", "usb-i2c"};
  app.add_option("--seconds", seconds, "measuring time per dialect")->check(CLI::Range(1.0, 600.0))->capture_default_str();
  app.add_option("--rate", rate, "the dashboard's --rate")->check(CLI::Range(1.0, 500.0))->capture_default_str();
  app.add_option("--dialects", dialects, "dialects of the simulated bench's translator")->delimiter(',');
  CLI11_PARSE(app, argc, argv);
  const auto dofbox = std::filesystem::canonical("/proc/self/exe").parent_path() / "dofbox";
  fmt::print("dofbox dashboard on the simulated bench (6 modules, --rate {}), a WebSocket client in the page's place\n",
             rate);
  for (const auto& dialect : dialects) {
    try {
      const Run r = measure(dofbox, dialect, seconds, rate);
      fmt::print("  {:<8} {:6.1f} samples/s per module delivered ({:.0f}/s for {} modules, target >= 50 per module); "
                 "server CPU {:.1f} % of one core ({:.2f} s over {:.1f} s)\n",
                 dialect, r.per_module_hz, r.all_hz, r.modules, 100.0 * r.cpu_share, r.cpu_s, r.seconds);
    } catch (const std::exception& e) {
      fmt::print(stderr, "bench_dashboard: {}: {}\n", dialect, e.what());
      return 1;
    }
  }
  return 0;
}
