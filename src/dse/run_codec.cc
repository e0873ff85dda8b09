#include "furrow/dse/run_codec.h"

#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace furrow {
namespace {

// Magic numbers: a request and an outcome cannot be read as each other.
constexpr std::uint64_t kRequestMagic = 0x46524e5251303031ull;  // "FRNRQ001"
constexpr std::uint64_t kOutcomeMagic = 0x46524e4f55303031ull;  // "FRNOU001"

class Writer {
 public:
  void U64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
  }
  void I64(std::int64_t v) { U64(static_cast<std::uint64_t>(v)); }
  void F64(double x) {
    std::uint64_t bits = 0;
    static_assert(sizeof(bits) == sizeof(x), "IEEE-754 double expected");
    std::memcpy(&bits, &x, sizeof(bits));
    U64(bits);
  }
  void Str(const std::string& s) {
    U64(s.size());
    out_ += s;
  }
  void Settings(const std::vector<ParameterSetting>& v) {
    U64(v.size());
    for (const auto& s : v) {
      Str(s.path);
      Str(s.yaml);
      Str(s.origin);
    }
  }
  std::string Take() { return std::move(out_); }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const std::string& in, const char* what) : in_(in), what_(what) {}
  std::uint64_t U64(const char* field) {
    Need(8, field);
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) {
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(in_[at_ + i])) << (8 * i);
    }
    at_ += 8;
    return v;
  }
  std::int64_t I64(const char* field) { return static_cast<std::int64_t>(U64(field)); }
  double F64(const char* field) {
    const std::uint64_t bits = U64(field);
    double x = 0.0;
    std::memcpy(&x, &bits, sizeof(x));
    return x;
  }
  std::string Str(const char* field) {
    const std::uint64_t n = U64(field);
    if (n > in_.size() - at_) Fail(field, "its length runs past the end");
    std::string s = in_.substr(at_, n);
    at_ += n;
    return s;
  }
  // A count of items of at least `min_bytes` each: bounded by what is left.
  std::size_t Count(const char* field, std::size_t min_bytes) {
    const std::uint64_t n = U64(field);
    if (n > (in_.size() - at_) / min_bytes) Fail(field, "its count runs past the end");
    return static_cast<std::size_t>(n);
  }
  std::vector<ParameterSetting> Settings(const char* field) {
    std::vector<ParameterSetting> v(Count(field, 24));
    for (auto& s : v) {
      s.path = Str(field);
      s.yaml = Str(field);
      s.origin = Str(field);
    }
    return v;
  }
  void Magic(std::uint64_t want) {
    if (U64("magic") != want) Fail("magic", "not this kind of message");
  }
  void End() {
    if (at_ != in_.size()) Fail("end", std::to_string(in_.size() - at_) + " bytes left over");
  }

 private:
  void Need(std::size_t n, const char* field) {
    if (in_.size() - at_ < n) Fail(field, "truncated");
  }
  [[noreturn]] void Fail(const char* field, const std::string& why) {
    throw std::runtime_error(std::string("malformed ") + what_ + " message at byte " +
                             std::to_string(at_) + " (" + field + "): " + why);
  }
  const std::string& in_;
  const char* what_;
  std::size_t at_ = 0;
};

}  // namespace

std::string EncodeRunRequest(const RunRequest& r) {
  Writer w;
  w.U64(kRequestMagic);
  w.I64(r.run_id);
  w.U64(r.candidate);
  w.U64(r.instance);
  w.I64(r.evaluation);
  w.U64(r.design.size());
  for (const auto& v : r.design) {
    w.Str(v.label);
    w.F64(v.number);
    w.U64(v.numeric ? 1 : 0);
    w.Settings(v.settings);
  }
  w.U64(r.seed);
  w.Settings(r.settings);
  w.Str(r.key);
  return w.Take();
}

RunRequest DecodeRunRequest(const std::string& bytes) {
  Reader rd(bytes, "run request");
  rd.Magic(kRequestMagic);
  RunRequest r;
  r.run_id = static_cast<long>(rd.I64("run_id"));
  r.candidate = static_cast<std::size_t>(rd.U64("candidate"));
  r.instance = static_cast<std::size_t>(rd.U64("instance"));
  r.evaluation = static_cast<int>(rd.I64("evaluation"));
  r.design.resize(rd.Count("design", 32));
  for (auto& v : r.design) {
    v.label = rd.Str("design label");
    v.number = rd.F64("design number");
    v.numeric = rd.U64("design numeric") != 0;
    v.settings = rd.Settings("design settings");
  }
  r.seed = rd.U64("seed");
  r.settings = rd.Settings("settings");
  r.key = rd.Str("key");
  rd.End();
  return r;
}

std::string EncodeRunOutcome(const RunOutcome& o) {
  Writer w;
  w.U64(kOutcomeMagic);
  w.Str(o.status);
  w.Str(o.message);
  w.U64(o.metrics.size());
  for (const auto& [name, value] : o.metrics) {
    w.Str(name);
    w.F64(value);
  }
  w.F64(o.wall_time_s);
  w.U64(o.path.size());
  for (const auto& [x, y] : o.path) {
    w.F64(x);
    w.F64(y);
  }
  w.Str(o.scene);
  return w.Take();
}

RunOutcome DecodeRunOutcome(const std::string& bytes) {
  Reader rd(bytes, "run outcome");
  rd.Magic(kOutcomeMagic);
  RunOutcome o;
  o.status = rd.Str("status");
  o.message = rd.Str("message");
  const std::size_t n = rd.Count("metrics", 16);
  for (std::size_t i = 0; i < n; ++i) {
    std::string name = rd.Str("metric name");
    o.metrics[std::move(name)] = rd.F64("metric value");
  }
  o.wall_time_s = rd.F64("wall_time_s");
  o.path.resize(rd.Count("path", 16));
  for (auto& [x, y] : o.path) {
    x = rd.F64("path x");
    y = rd.F64("path y");
  }
  o.scene = rd.Str("scene");
  rd.End();
  return o;
}

}  // namespace furrow
