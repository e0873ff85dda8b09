// libFuzzer harness of the LCM bridge's decoders: the input is the bytes of
// one received message. They are decoded as every Furrow message type, as
// the bridge's typed subscriptions do (lcm_detail::Decode: fingerprint,
// plausible lengths, exact size), and what decodes goes where the bridge's
// users put it: FromMessage into the contract types and the monitored
// assembler of the controller node. The catalog (furrow spy) describes the
// bytes too. None of this may throw or read outside the bytes.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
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
#include <limits>

#include "furrow/lcm/contract_messages.h"
#include "furrow/lcm/lcm_bridge.h"
#include "furrow/lcm/message_catalog.h"

namespace {

template <class Msg>
bool DecodeAs(const std::uint8_t* data, int size, Msg* msg) {
  return furrow::lcm_detail::Decode(data, size, msg);
}

// A monitored message: its contract value, then the assembler.
template <class Msg, class Value>
void Monitored(const std::uint8_t* data, int size,
               furrow::MonitoredAssembler* assembler) {
  Msg msg{};
  if (!DecodeAs(data, size, &msg)) return;
  Value value{};
  (void)furrow::FromMessage(msg, &value);
  (void)assembler->Apply(msg);
}

void DecodeAll(const std::uint8_t* data, int size) {
  furrow::MonitoredAssembler assembler;
  Monitored<furrow_lcm::pose_t, furrow::PoseMeasurement>(data, size, &assembler);
  Monitored<furrow_lcm::gnss_t, furrow::GnssMeasurement>(data, size, &assembler);
  Monitored<furrow_lcm::imu_t, furrow::ImuMeasurement>(data, size, &assembler);
  Monitored<furrow_lcm::encoders_t, furrow::EncoderMeasurement>(data, size,
                                                                &assembler);
  Monitored<furrow_lcm::tag_edge_t, furrow::TagEdge>(data, size, &assembler);
  Monitored<furrow_lcm::vision_t, furrow::VisionMeasurement>(data, size,
                                                             &assembler);
  Monitored<furrow_lcm::radius_t, furrow::RadiusMeasurement>(data, size,
                                                             &assembler);
  Monitored<furrow_lcm::arm_t, furrow::ArmMeasurement>(data, size, &assembler);
  if (furrow_lcm::command_t m{}; DecodeAs(data, size, &m)) {
    furrow::Controlled c;
    (void)furrow::FromMessage(m, &c);
  }
  if (furrow_lcm::estimator_state_t m{}; DecodeAs(data, size, &m)) {
    furrow::MissionReport r;
    furrow::TimeNs t_ns = 0;
    (void)furrow::FromMessage(m, &r, &t_ns);
  }
  if (furrow_lcm::event_t m{}; DecodeAs(data, size, &m)) {
    furrow::HealthWarning w;
    (void)furrow::FromMessage(m, &w);
  }
  furrow_lcm::control_tick_t tick{};
  (void)DecodeAs(data, size, &tick);
  furrow_lcm::vehicle_state_t state{};
  (void)DecodeAs(data, size, &state);
  furrow_lcm::landmark_t landmark{};
  (void)DecodeAs(data, size, &landmark);
  (void)furrow::DescribeMessage(data, size);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data,
                                      std::size_t size) {
  if (size > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    return 0;
  }
  try {
    DecodeAll(data, static_cast<int>(size));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "furrow fuzz: an LCM decoder threw: %s\n", e.what());
    std::abort();
  }
  return 0;
}
