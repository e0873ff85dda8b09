#pragma once
// `furrow spy`: a terminal monitor of LCM traffic (see spy_command.cc).

#include <string>

#include "furrow/lcm/lcm_bridge.h"

namespace CLI {
class App;
}  // namespace CLI

namespace furrow_cli {

/// Options of `furrow spy`.
struct SpyArgs {
  /// LCM provider URL: udpm://... (another process's traffic on this host),
  /// file:///path.lcmlog (replays a log; ends at its end).
  std::string url = furrow::kDefaultLcmUrl;
  /// Channel pattern: a regular expression matched against the whole name.
  std::string channels = ".*";
  /// Seconds to monitor; 0: until interrupted (Ctrl-C).
  double duration_s = 0;
  /// Seconds between two tables, in [0.05, 3600].
  double refresh_s = 1.0;
  /// Print a single table, after duration_s (or after one refresh_s if
  /// duration_s is 0), and exit: for scripts and tests.
  bool once = false;
};

/// Registers the `spy` subcommand on `app`, filling *args (which must
/// outlive the parse): positional `url`, `--channels REGEX`, `--duration S`,
/// `--refresh S`, `--once`. Returns the subcommand.
CLI::App* AddSpyCommand(CLI::App* app, SpyArgs* args);

/// Subscribes to `args.channels` on `args.url` and prints a table every
/// refresh interval: per channel the message type (recognised by its
/// fingerprint, furrow::DescribeMessage), the message count, the rate over
/// the last 5 s, the decode failures and the latest message's values. On a
/// terminal each table redraws the screen; otherwise tables follow each
/// other separated by a blank line. SIGINT (Ctrl-C) or SIGTERM, the end of
/// --duration or of a replayed log print a last table and return kExitOk.
/// A bad argument or an URL LCM cannot open: a message naming it on stderr
/// and kExitBadInput; an LCM error while receiving: kExitSimFailed.
int SpyCommand(const SpyArgs& args);

}  // namespace furrow_cli
