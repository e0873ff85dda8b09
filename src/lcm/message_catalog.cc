#include "furrow/lcm/message_catalog.h"

#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <furrow_lcm/arm_t.hpp>
#include <furrow_lcm/command_t.hpp>
#include <furrow_lcm/control_tick_t.hpp>
#include <furrow_lcm/encoders_t.hpp>
#include <furrow_lcm/estimator_state_t.hpp>
#include <furrow_lcm/event_t.hpp>
#include <furrow_lcm/gnss_t.hpp>
#include <furrow_lcm/imu_t.hpp>
#include <furrow_lcm/landmark_t.hpp>
#include <furrow_lcm/pose_t.hpp>
#include <furrow_lcm/radius_t.hpp>
#include <furrow_lcm/tag_edge_t.hpp>
#include <furrow_lcm/vehicle_state_t.hpp>
#include <furrow_lcm/vision_t.hpp>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "furrow/lcm/lcm_bridge.h"
#include "furrow/lcm/message_fields.h"

namespace furrow {
namespace {

constexpr int kFingerprintBytes = 8;

// Appends `s` double-quoted, with C escapes for quotes, backslashes, control
// characters and bytes that are not valid UTF-8 (so the text stays one
// printable line whatever the bytes were).
void AppendQuoted(const std::string& s, std::string* out) {
  out->push_back('"');
  const std::size_t n = s.size();
  std::size_t i = 0;
  while (i < n) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == '"' || c == '\\') {
      out->push_back('\\');
      out->push_back(static_cast<char>(c));
      ++i;
      continue;
    }
    if (c == '\n' || c == '\t' || c == '\r') {
      out->push_back('\\');
      out->push_back(c == '\n' ? 'n' : c == '\t' ? 't' : 'r');
      ++i;
      continue;
    }
    if (c >= 0x20 && c < 0x7f) {
      out->push_back(static_cast<char>(c));
      ++i;
      continue;
    }
    // A well-formed UTF-8 sequence of a printable code point (not C1) is
    // kept; anything else is escaped byte by byte.
    std::size_t len = 0;
    std::uint32_t cp = 0;
    if (c >= 0xc2 && c <= 0xdf) {
      len = 2;
      cp = c & 0x1fu;
    } else if (c >= 0xe0 && c <= 0xef) {
      len = 3;
      cp = c & 0x0fu;
    } else if (c >= 0xf0 && c <= 0xf4) {
      len = 4;
      cp = c & 0x07u;
    }
    bool valid = len > 0 && i + len <= n;
    for (std::size_t k = 1; valid && k < len; ++k) {
      const auto cc = static_cast<unsigned char>(s[i + k]);
      if ((cc & 0xc0u) != 0x80u) valid = false;
      cp = (cp << 6) | (cc & 0x3fu);
    }
    if (valid) {
      const bool overlong = (len == 3 && cp < 0x800) ||
                            (len == 4 && (cp < 0x10000 || cp > 0x10ffff));
      const bool surrogate = cp >= 0xd800 && cp <= 0xdfff;
      const bool c1 = cp < 0xa0;
      valid = !overlong && !surrogate && !c1;
    }
    if (valid) {
      out->append(s, i, len);
      i += len;
    } else {
      char b[8];
      std::snprintf(b, sizeof(b), "\\x%02x", static_cast<unsigned>(c));
      out->append(b);
      ++i;
    }
  }
  out->push_back('"');
}

// The key=value text of one message, in field order, and the number of
// bytes those fields take on the wire: when that is not the message's size,
// the catalog is missing a field (it says so instead of hiding it).
class FieldText {
 public:
  explicit FieldText(char separator) : separator_(separator) {}

  void Field(const char* key, std::int64_t v) {
    Key(key);
    char b[24];
    std::snprintf(b, sizeof(b), "%" PRId64, v);
    text_.append(b);
    wire_bytes_ += 8;
    if (std::strcmp(key, "utime") == 0) {
      utime_ = v;
      has_utime_ = true;
    }
  }
  void Field(const char* key, std::int32_t v) {
    Key(key);
    text_.append(std::to_string(v));
    wire_bytes_ += 4;
  }
  void Field(const char* key, std::int8_t v) {
    Key(key);
    text_.append(std::to_string(static_cast<int>(v)));
    wire_bytes_ += 1;
  }
  /// An LCM boolean (int8 in the generated C++): true, false, or the byte's
  /// value if it is neither 0 nor 1.
  void Flag(const char* key, std::int8_t v) {
    Key(key);
    text_.append(v == 0   ? "false"
                 : v == 1 ? "true"
                          : std::to_string(static_cast<int>(v)));
    wire_bytes_ += 1;
  }
  void Field(const char* key, double v) {
    Key(key);
    char b[32];
    std::snprintf(b, sizeof(b), "%.6g", v);
    text_.append(b);
    wire_bytes_ += 8;
  }
  void Field(const char* key, const std::string& v) {
    Key(key);
    AppendQuoted(v, &text_);
    wire_bytes_ += 4 + static_cast<long>(v.size()) + 1;
  }
  /// A value already formatted (an array of structs), taking `wire_bytes`.
  void Formatted(const char* key, const std::string& v, long wire_bytes) {
    Key(key);
    text_.append(v);
    wire_bytes_ += wire_bytes;
  }

  const std::string& text() const { return text_; }
  long wire_bytes() const { return wire_bytes_; }
  std::int64_t utime() const { return utime_; }
  bool has_utime() const { return has_utime_; }

 private:
  void Key(const char* key) {
    if (!text_.empty()) text_.push_back(separator_);
    text_.append(key);
    text_.push_back('=');
  }

  char separator_;
  std::string text_;
  long wire_bytes_ = 0;
  std::int64_t utime_ = 0;
  bool has_utime_ = false;
};

// ---- the fields of each type: its list in message_fields.h ----------------
// When a .lcm file gains a field that the list does not name,
// DescribeMessage reports "+N bytes in fields the catalog does not list"
// (and the catalog test fails).

template <class Msg>
void Fields(const Msg& m, FieldText* f);

// An array of structs as [{k=v,k=v},{...}].
template <class Element>
void StructArray(const char* key, const std::vector<Element>& elements,
                 FieldText* f) {
  std::string text = "[";
  long bytes = 0;
  for (std::size_t i = 0; i < elements.size(); ++i) {
    FieldText element(',');
    Fields(elements[i], &element);
    if (i > 0) text.push_back(',');
    text.push_back('{');
    text.append(element.text());
    text.push_back('}');
    bytes += element.wire_bytes();
  }
  text.push_back(']');
  f->Formatted(key, text, bytes);
}

// The visitor that prints a message's fields, whatever part they carry.
template <class Msg>
class FieldPrinter {
 public:
  FieldPrinter(const Msg& m, FieldText* f) : m_(m), f_(f) {}

  template <class T>
  void Wire(const char* name, T Msg::*member, std::string_view unit) {
    Print(name, m_.*member, unit);
  }
  template <class PM, class T>
  void Field(const char* name, const PM&, T Msg::*member,
             std::string_view unit) {
    Print(name, m_.*member, unit);
  }
  template <class T, class E, class D>
  void Converted(const char* name, T Msg::*member, std::string_view unit,
                 const E&, const D&) {
    Print(name, m_.*member, unit);
  }
  template <class CP, class C, class AP, class A>
  void Sequence(const char* count_name, const CP&, C Msg::*count,
                const char* name, const AP&, A Msg::*array) {
    Print(count_name, m_.*count, "1");
    StructArray(name, m_.*array, f_);
  }

 private:
  template <class T>
  void Print(const char* name, const T& v, std::string_view unit) {
    if constexpr (std::is_same_v<T, std::int8_t>) {
      if (unit == kBoolUnit) {
        f_->Flag(name, v);
        return;
      }
    }
    f_->Field(name, v);
  }

  const Msg& m_;
  FieldText* f_;
};

template <class Msg>
void Fields(const Msg& m, FieldText* f) {
  FieldPrinter<Msg> printer(m, f);
  MessageFields<Msg>::Visit(printer);
}

// ---- decoding ---------------------------------------------------------------

template <class Msg>
std::string TypeName() {
  return std::string("furrow_lcm.") + Msg::getTypeName();
}

// Decodes a message from the start of data[0, size): the number of bytes it
// took (<= size), or -1 if the bytes do not decode. Never throws: the raw
// checks reject lengths that would make the generated decoder read or
// allocate beyond the buffer, and what the decoder throws is caught.
template <class Msg>
int DecodePrefix(const std::uint8_t* data, int size, Msg* msg) {
  if (!lcm_detail::PlausibleEncoding(msg, data, size)) return -1;
  try {
    const int n = msg->decode(data, 0, size);
    return n >= 0 && n <= size ? n : -1;
  } catch (...) {
    return -1;
  }
}

template <class Msg>
DecodedMessage Describe(const std::uint8_t* data, int size) {
  DecodedMessage out;
  out.type = TypeName<Msg>();
  Msg msg{};
  const int n = DecodePrefix(data, size, &msg);
  if (n < 0) {
    const Msg empty{};
    out.text = "malformed " + out.type + ": " + std::to_string(size) +
               " bytes do not decode (truncated or corrupt; the smallest is " +
               std::to_string(empty.getEncodedSize()) + " bytes)";
    return out;
  }
  if (n != size) {
    out.text = "malformed " + out.type + ": " + std::to_string(size - n) +
               " bytes after a " + std::to_string(n) + "-byte message";
    return out;
  }
  FieldText fields(' ');
  Fields(msg, &fields);
  out.ok = true;
  out.text = fields.text();
  const long unlisted = size - kFingerprintBytes - fields.wire_bytes();
  if (unlisted != 0) {
    out.text += " (+" + std::to_string(unlisted) +
                " bytes in fields the catalog does not list)";
  }
  out.utime = fields.utime();
  out.has_utime = fields.has_utime();
  return out;
}

struct CatalogEntry {
  std::int64_t fingerprint;
  std::string type;
  DecodedMessage (*describe)(const std::uint8_t*, int);
};

template <class Msg>
CatalogEntry Entry() {
  return {Msg::getHash(), TypeName<Msg>(), &Describe<Msg>};
}

const std::vector<CatalogEntry>& Catalog() {
  static const std::vector<CatalogEntry> catalog = {
      Entry<furrow_lcm::vehicle_state_t>(),
      Entry<furrow_lcm::pose_t>(),
      Entry<furrow_lcm::gnss_t>(),
      Entry<furrow_lcm::imu_t>(),
      Entry<furrow_lcm::encoders_t>(),
      Entry<furrow_lcm::tag_edge_t>(),
      Entry<furrow_lcm::landmark_t>(),
      Entry<furrow_lcm::vision_t>(),
      Entry<furrow_lcm::radius_t>(),
      Entry<furrow_lcm::arm_t>(),
      Entry<furrow_lcm::command_t>(),
      Entry<furrow_lcm::control_tick_t>(),
      Entry<furrow_lcm::estimator_state_t>(),
      Entry<furrow_lcm::event_t>(),
  };
  return catalog;
}

DecodedMessage DescribeUnchecked(const std::uint8_t* data, int size) {
  DecodedMessage out;
  if (data == nullptr || size < 0) {
    out.text = "no message data (size " + std::to_string(size) + ")";
    return out;
  }
  if (size < kFingerprintBytes) {
    out.text = "too short for an LCM message: " + std::to_string(size) +
               " bytes (the fingerprint alone is 8)";
    return out;
  }
  std::uint64_t fingerprint = 0;
  for (int i = 0; i < kFingerprintBytes; ++i) {
    fingerprint = (fingerprint << 8) | data[i];
  }
  for (const CatalogEntry& e : Catalog()) {
    if (static_cast<std::uint64_t>(e.fingerprint) == fingerprint) {
      return e.describe(data, size);
    }
  }
  char b[96];
  std::snprintf(b, sizeof(b),
                "unknown type (fingerprint 0x%016" PRIx64 ") %d bytes",
                fingerprint, size);
  out.text = b;
  return out;
}

}  // namespace

DecodedMessage DescribeMessage(const std::uint8_t* data, int size) {
  try {
    return DescribeUnchecked(data, size);
  } catch (...) {  // out of memory for the text
    DecodedMessage out;
    out.text = "cannot describe the message";
    return out;
  }
}

const std::vector<std::string>& KnownMessageTypes() {
  static const std::vector<std::string> types = [] {
    std::vector<std::string> t;
    for (const CatalogEntry& e : Catalog()) t.push_back(e.type);
    return t;
  }();
  return types;
}

}  // namespace furrow
