// `furrow spy`: a terminal monitor of LCM traffic. A thin layer over
// furrow::DescribeMessage: it subscribes raw to a channel pattern (LCM
// directly, because the monitor needs each message's channel name), counts
// what arrives per channel and prints a table every refresh interval.

#include "spy_command.h"

#include <signal.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <lcm/lcm-cpp.hpp>
#include <limits>
#include <map>
#include <regex>
#include <string>

#include "furrow/lcm/message_catalog.h"
#include "study_command.h"

namespace furrow_cli {
namespace {

using Clock = std::chrono::steady_clock;

/// The sliding window of the rate column: 50 buckets of 0.1 s (5 s).
constexpr std::int64_t kRateBuckets = 50;
constexpr std::int64_t kRateBucketUs = 100'000;
/// Width of the latest-values column when stdout is not a terminal.
constexpr int kPlainValuesWidth = 100;
/// Longest channel name shown in full.
constexpr int kMaxChannelWidth = 40;
/// Longest wait in one LCM call, so that a signal is seen promptly.
constexpr int kMaxWaitMs = 100;

volatile std::sig_atomic_t g_stop = 0;

extern "C" void OnStopSignal(int) { g_stop = 1; }

// Installs OnStopSignal for SIGINT and SIGTERM (without SA_RESTART, so a
// waiting select() returns at once) and restores the previous handlers.
class StopSignals {
 public:
  StopSignals() {
    g_stop = 0;
    struct sigaction sa {};
    sa.sa_handler = OnStopSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

// Length in code points of UTF-8 text (continuation bytes do not count).
int Columns(const std::string& s) {
  int n = 0;
  for (char c : s) {
    if ((static_cast<unsigned char>(c) & 0xc0u) != 0x80u) ++n;
  }
  return n;
}

// `s` cut to at most `width` columns, ending in "..." when cut, never in the
// middle of a UTF-8 sequence.
std::string Fit(const std::string& s, int width) {
  if (width <= 0) return "";
  if (Columns(s) <= width) return s;
  const int keep = std::max(0, width - 3);
  int n = 0;
  std::size_t i = 0;
  for (; i < s.size(); ++i) {
    if ((static_cast<unsigned char>(s[i]) & 0xc0u) != 0x80u) {
      if (n == keep) break;
      ++n;
    }
  }
  return s.substr(0, i) +
         std::string(static_cast<std::size_t>(width - keep), '.');
}

// A channel name made printable: control characters become '?'.
std::string Printable(const std::string& s) {
  std::string out = s;
  for (char& c : out) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) c = '?';
  }
  return out;
}

std::string PadRight(const std::string& s, int width) {
  const int n = Columns(s);
  return n >= width ? s
                    : s + std::string(static_cast<std::size_t>(width - n), ' ');
}

std::string PadLeft(const std::string& s, int width) {
  const int n = Columns(s);
  return n >= width ? s
                    : std::string(static_cast<std::size_t>(width - n), ' ') + s;
}

// Microseconds of the monotonic clock.
std::int64_t NowMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             Clock::now().time_since_epoch())
      .count();
}

// Arrivals over the last kRateWindowS, in buckets of kRateBucketUs: memory
// and time per message do not grow with the rate.
class RateWindow {
 public:
  RateWindow() { ids_.fill(std::numeric_limits<std::int64_t>::min()); }

  void Add(std::int64_t now_us) {
    const std::int64_t id = now_us / kRateBucketUs;
    const std::size_t slot = static_cast<std::size_t>(id % kRateBuckets);
    if (ids_[slot] != id) {
      ids_[slot] = id;
      counts_[slot] = 0;
    }
    ++counts_[slot];
  }

  // Messages per second since max(start_us, the window's start), at now_us.
  double Hz(std::int64_t now_us, std::int64_t start_us) const {
    const std::int64_t id = now_us / kRateBucketUs;
    long n = 0;
    for (std::size_t k = 0; k < counts_.size(); ++k) {
      if (ids_[k] > id - kRateBuckets && ids_[k] <= id) n += counts_[k];
    }
    const std::int64_t from =
        std::max(start_us, (id - kRateBuckets + 1) * kRateBucketUs);
    const double span_s = static_cast<double>(now_us - from) * 1e-6;
    return span_s > 0.0 ? static_cast<double>(n) / span_s : 0.0;
  }

 private:
  std::array<long, kRateBuckets> counts_{};
  std::array<std::int64_t, kRateBuckets> ids_{};
};

// What the monitor knows of one channel.
struct ChannelStats {
  std::string type;    // of the latest message; "?" if its type is unknown
  long count = 0;      // messages received
  long failures = 0;   // known fingerprint that did not decode, or too short
  std::string latest;  // DescribeMessage text of the latest message
  RateWindow rate;
};

// Per-channel counts, rates and latest values, and their table. Times are
// microseconds of the monotonic clock: rates are receive rates (a log
// replayed with ?speed=0 arrives as fast as it can be read).
class Monitor {
 public:
  explicit Monitor(std::int64_t start_us) : start_us_(start_us) {}

  // Counts one message of `size` bytes on `channel`, received at `now_us`.
  void Add(const std::string& channel, const std::uint8_t* data, int size,
           std::int64_t now_us) {
    ChannelStats& c = channels_[channel];
    const furrow::DecodedMessage d = furrow::DescribeMessage(data, size);
    ++c.count;
    ++total_;
    const bool short_message = d.type.empty() && size < 8;
    if (!d.ok && (!d.type.empty() || short_message)) ++c.failures;
    c.type = d.type.empty() ? "?" : d.type;
    c.latest = d.text;
    c.rate.Add(now_us);
  }

  // The table at `now_us`: a header line, then one line per channel (by name),
  // each at most `width` columns wide if width > 0; otherwise the values
  // column is cut to kPlainValuesWidth.
  std::string Table(std::int64_t now_us, int width, const std::string& url,
                    const std::string& pattern, const char* note) {
    const double elapsed_s = static_cast<double>(now_us - start_us_) * 1e-6;
    char head[160];
    std::snprintf(head, sizeof(head),
                  "furrow spy  %.1f s  %ld messages on %zu channels%s  ",
                  elapsed_s, total_, channels_.size(), note);
    std::string out =
        head + Printable(url) + "  channels " + Printable(pattern);
    if (width > 0) out = Fit(out, width);
    out += "\n";

    int channel_w = 7;  // "CHANNEL"
    int type_w = 4;     // "TYPE"
    for (const auto& [name, c] : channels_) {
      channel_w = std::max(
          channel_w, std::min(kMaxChannelWidth, Columns(Printable(name))));
      type_w = std::max(type_w, Columns(c.type));
    }
    const auto row = [&](const std::string& channel, const std::string& type,
                         const std::string& count, const std::string& hz,
                         const std::string& fail, const std::string& latest) {
      std::string line = PadRight(Fit(channel, channel_w), channel_w) + "  " +
                         PadRight(type, type_w) + "  " + PadLeft(count, 8) +
                         "  " + PadLeft(hz, 8) + "  " + PadLeft(fail, 5) + "  ";
      const int room =
          width > 0 ? std::max(10, width - Columns(line)) : kPlainValuesWidth;
      line += Fit(latest, room);
      if (width > 0) line = Fit(line, width);
      return line + "\n";
    };
    out += row("CHANNEL", "TYPE", "COUNT", "HZ", "FAIL", "LATEST");
    if (channels_.empty()) out += "(no messages yet)\n";
    for (const auto& [name, c] : channels_) {
      char hz_text[32];
      std::snprintf(hz_text, sizeof(hz_text), "%.1f",
                    c.rate.Hz(now_us, start_us_));
      out += row(Printable(name), c.type, std::to_string(c.count), hz_text,
                 std::to_string(c.failures), c.latest);
    }
    return out;
  }

 private:
  std::int64_t start_us_;
  long total_ = 0;
  std::map<std::string, ChannelStats> channels_;
};

// LCM's callback (through its C core): nothing may throw across it.
void OnMessage(const lcm::ReceiveBuffer* rbuf, const std::string& channel,
               Monitor* monitor) {
  if (rbuf == nullptr) return;
  try {
    const int size = rbuf->data_size > static_cast<std::uint32_t>(
                                           std::numeric_limits<int>::max())
                         ? std::numeric_limits<int>::max()
                         : static_cast<int>(rbuf->data_size);
    monitor->Add(channel, static_cast<const std::uint8_t*>(rbuf->data), size,
                 NowMicros());
  } catch (...) {
    // Out of memory for the statistics: drop this message.
  }
}

// Columns of the terminal on stdout, 0 if it is not one (or unknown).
int TerminalWidth(bool tty) {
  if (!tty) return 0;
  struct winsize ws {};
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 1) {
    return ws.ws_col - 1;  // a full last column makes some terminals wrap
  }
  return 80;
}

bool CheckArgs(const SpyArgs& a) {
  if (a.url.empty()) {
    std::fprintf(stderr,
                 "error: url '': expected an LCM provider URL, e.g. %s or "
                 "file:///path.lcmlog\n",
                 furrow::kDefaultLcmUrl);
    return false;
  }
  if (!std::isfinite(a.duration_s) || a.duration_s < 0.0 ||
      a.duration_s > 1e7) {
    std::fprintf(stderr,
                 "error: --duration %g: expected a number of seconds in "
                 "[0, 1e7] (0: until interrupted)\n",
                 a.duration_s);
    return false;
  }
  if (!std::isfinite(a.refresh_s) || a.refresh_s < 0.05 ||
      a.refresh_s > 3600.0) {
    std::fprintf(stderr,
                 "error: --refresh %g: expected a number of seconds in "
                 "[0.05, 3600]\n",
                 a.refresh_s);
    return false;
  }
  if (a.channels.empty()) {
    std::fprintf(stderr,
                 "error: --channels '': expected a regular expression of "
                 "channel names, e.g. '.*' or 'FURROW_.*'\n");
    return false;
  }
  try {
    // LCM matches with GLib's (Perl-like) regular expressions; ECMAScript
    // is the closest std::regex grammar.
    const std::regex re(a.channels);
  } catch (const std::regex_error& e) {
    std::fprintf(stderr,
                 "error: --channels '%s': not a valid regular expression "
                 "(%s)\n",
                 a.channels.c_str(), e.what());
    return false;
  }
  return true;
}

Clock::duration Seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(s));
}

}  // namespace

CLI::App* AddSpyCommand(CLI::App* app, SpyArgs* args) {
  CLI::App* spy = app->add_subcommand(
      "spy",
      "Monitor LCM traffic: per channel the message type, count, rate, "
      "decode failures and latest values");
  spy->add_option("url", args->url,
                  "LCM provider URL (udpm://..., file:///log.lcmlog)")
      ->capture_default_str();
  spy->add_option("--channels", args->channels,
                  "Channels to monitor: a regular expression matched against "
                  "the whole name")
      ->capture_default_str();
  spy->add_option("--duration", args->duration_s,
                  "Seconds to monitor (0: until Ctrl-C)")
      ->capture_default_str();
  spy->add_option("--refresh", args->refresh_s, "Seconds between tables")
      ->capture_default_str();
  spy->add_flag("--once", args->once,
                "Print one table after --duration (or one --refresh "
                "interval) and exit");
  return spy;
}

int SpyCommand(const SpyArgs& args) {
  if (!CheckArgs(args)) return kExitBadInput;
  lcm::LCM lcm(args.url);
  if (!lcm.good()) {
    // LCM has printed why; add what it does not say.
    const char* hint =
        args.url.rfind("udpm://", 0) == 0
            ? " (udpm:// needs a multicast route, e.g. 'ip route add "
              "224.0.0.0/4 dev lo')"
        : args.url.rfind("file://", 0) == 0
            ? ""
            : " (expected udpm://..., memq:// or file:///path.lcmlog)";
    std::fprintf(stderr, "error: url '%s': LCM could not start%s\n",
                 args.url.c_str(), hint);
    return kExitBadInput;
  }
  const Clock::time_point start = Clock::now();
  const bool log_replay = args.url.rfind("file://", 0) == 0;
  Monitor monitor(NowMicros());
  if (lcm.subscribeFunction<Monitor*>(args.channels, &OnMessage, &monitor) ==
      nullptr) {
    std::fprintf(stderr, "error: --channels '%s': LCM cannot subscribe\n",
                 args.channels.c_str());
    return kExitBadInput;
  }
  const bool tty = isatty(STDOUT_FILENO) != 0;
  bool first_table = true;
  const auto print = [&](const char* note) {
    const std::string table = monitor.Table(NowMicros(), TerminalWidth(tty),
                                            args.url, args.channels, note);
    if (tty) {
      std::fputs("\x1b[H\x1b[2J", stdout);
    } else if (!first_table) {
      std::fputs("\n", stdout);
    }
    std::fputs(table.c_str(), stdout);
    std::fflush(stdout);
    first_table = false;
  };

  const Clock::duration refresh = Seconds(args.refresh_s);
  const double run_s = args.duration_s > 0.0
                           ? args.duration_s
                           : (args.once ? args.refresh_s : 0.0);
  const Clock::time_point end =
      run_s > 0.0 ? start + Seconds(run_s) : Clock::time_point::max();
  Clock::time_point next_table = start + refresh;
  const char* note = "";
  StopSignals signals;
  for (;;) {
    if (g_stop) {
      note = "  (interrupted)";
      break;
    }
    const Clock::time_point now = Clock::now();
    if (now >= end) break;
    if (!args.once && now >= next_table) {
      print("");
      while (next_table <= now) next_table += refresh;
    }
    Clock::time_point until =
        std::min(end, now + std::chrono::milliseconds(kMaxWaitMs));
    if (!args.once) until = std::min(until, next_table);
    const auto wait = std::chrono::ceil<std::chrono::milliseconds>(until - now);
    const int rc = lcm.handleTimeout(
        static_cast<int>(std::max<long long>(0, wait.count())));
    if (rc < 0) {
      if (g_stop) continue;  // a signal interrupted the wait
      if (log_replay) {
        note = "  (end of log)";
        break;
      }
      print("  (LCM error)");
      std::fprintf(stderr, "error: url '%s': LCM failed while receiving\n",
                   args.url.c_str());
      return kExitSimFailed;
    }
  }
  print(note);
  return kExitOk;
}

}  // namespace furrow_cli
