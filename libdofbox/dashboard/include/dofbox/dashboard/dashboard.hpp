#pragma once
// `dofbox dashboard`: the bench in a browser. A page on http://127.0.0.1:PORT/ plots
// position, setpoint, current and PWM of every module live, and carries the bench
// tool's controls (mode, setpoint, gains, PWM limit, a step experiment drawn with the
// model's prediction, stop all) over one WebSocket (dashboard_messages.hpp). The page
// and its plotting library (uPlot, installed by scripts/install-deps.sh) are served from
// the toolkit's data (data/dashboard/): no network is needed.
//
// One writer: the dashboard opens the port as every program does (exclusive; a port
// held by another program is shown on the page with its holder, and retried). Only the
// first page that connects drives the modules; others watch. Every motor stops when
// that page closes or its connection drops (WebSocket pings; a silent page is dropped
// after kPageTimeout_s), on Ctrl-C, and on any error; the module watchdog is armed
// before a motor is enabled.
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>

#include "dofbox/lab/bench_connection.hpp"

namespace dofbox {

/// A page that answers no ping for this long is taken as gone: motors off.
inline constexpr double kPageTimeout_s = 5.0;

struct DashboardOptions {
  std::string listen_address{"127.0.0.1"};  ///< anything but loopback prints a warning
  int http_port{8080};                      ///< 0: any free port (printed)
  double sample_rate_hz{100.0};             ///< per module, at most
  std::string results_root;                 ///< where ex04/ex05 ran (empty: the default results root)
  double watchdog_ms{500.0};
};

/// Adds the `dashboard` subcommand and its options to the bench tool.
CLI::App* add_dashboard_command(CLI::App& app, DashboardOptions& options);

/// Serves the dashboard until Ctrl-C / SIGTERM (interrupt.hpp's handlers must be
/// installed); returns the exit code (0, 1 runtime failure, 2 bad options, 130 Ctrl-C).
int run_dashboard(const BenchOptions& bench, const DashboardOptions& options);

}  // namespace dofbox
