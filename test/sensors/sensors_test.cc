// Sensor models against independent references: encoder counts equal the
// true wheel rotation to within one count; tag edges located at the
// analytic crossing instants of a straight constant-speed run and reported
// at the next poll; bit-identical streams for the same seed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "furrow/core/angles.h"
#include "furrow/plant/four_wheel_vehicle.h"
#include "furrow/sensors/gnss.h"
#include "furrow/sensors/imu.h"
#include "furrow/sensors/tag_reader.h"
#include "furrow/sensors/wheel_encoders.h"
#include "furrow/sim/cosimulator.h"

namespace furrow {
namespace {

constexpr TimeNs kMs = 1'000'000;

TEST(WheelEncodersTest, CountIsFloorOfRevolutions) {
  EXPECT_EQ(WheelEncoders::Count(0.0, 1024), 0);
  EXPECT_EQ(WheelEncoders::Count(2 * kPi, 1024), 1024);
  EXPECT_EQ(WheelEncoders::Count(2 * kPi * 10.5 + 1e-9, 1024), 10752);
  EXPECT_EQ(WheelEncoders::Count(-1e-9, 1024), -1);
}

class HoldSpeed final : public ControllerTask {
 public:
  explicit HoldSpeed(double u) : u_(u) {}
  void Step(TimeNs, const Monitored&, Controlled* c) override {
    c->speed_cmd_mps = u_;
  }

 private:
  double u_;
};

class EncoderProbe final : public SensorTask {
 public:
  explicit EncoderProbe(WheelEncoders* e) : e_(e) {}
  void Sample(TimeNs t, const PlantOutputs& y, Monitored* m) override {
    e_->Poll(t, y, &m->encoders);
    distance = y.distance_m;
    radius = y.wheel_radius_m[kRearLeft];
    const double revs = y.wheel_angle_rad[kRearLeft] / (2 * kPi) * 1024;
    worst = std::max(worst, std::fabs(revs - static_cast<double>(
                                                 m->encoders.rear_left_count)));
  }
  double worst = 0.0, distance = 0.0, radius = 0.0;

 private:
  WheelEncoders* e_;
};

// A straight run at 0.25 m/s for 40 s with a full tank: at every poll the
// count is within one count of G_o times the true revolutions, and the
// total matches the distance over the loaded effective radius.
TEST(WheelEncodersTest, CountsFollowTheTrueRotation) {
  FourWheelParams p;
  p.rear_tyre.unloaded_radius_m = 0.2;
  p.front_tyre.unloaded_radius_m = 0.2;
  p.payload_initial_kg = 600.0;
  p.initial_speed_mps = 0.25;
  CoSimOptions o;
  o.duration_ns = 40 * kNsPerSec;
  o.stop_when_controllers_done = false;
  CoSimulator sim(std::make_unique<FourWheelVehicle>(p), o);
  sim.AddController("hold", std::make_unique<HoldSpeed>(0.25), 50 * kMs);
  WheelEncoderParams ep;
  WheelEncoders enc(ep);
  auto* probe = static_cast<EncoderProbe*>(
      sim.AddSensor("enc", std::make_unique<EncoderProbe>(&enc), 20 * kMs));
  ASSERT_TRUE(sim.Run().ok());
  EXPECT_LT(probe->worst, 1.0);
  // The distance driven over the loaded R_e = R0 - Fz / (3 k_z), in counts.
  FourWheelVehicle v(p);
  v.SetInputs(Controlled{0.25, 0.0});  // cruising: no load transfer
  std::vector<double> x(FourWheelVehicle::kNumStates);
  v.InitialState(x.data());
  const double fz = v.ComputeWheels(x.data()).fz[kRearLeft];
  const double re = 0.2 - fz / (3.0 * p.rear_tyre.vertical_stiffness_n_per_m);
  EXPECT_NEAR(probe->radius, re, 1e-9);
  const double expected = probe->distance / (2 * kPi * re) * 1024;
  EXPECT_NEAR(static_cast<double>(sim.monitored().encoders.rear_left_count),
              expected, 1.0);
}

class TagProbe final : public RootSource {
 public:
  explicit TagProbe(TagReaders* r) : r_(r) {}
  int num_roots() const override { return r_->num_roots(); }
  void Roots(const Pose2& pose, double* g) const override { r_->Roots(pose, g); }
  void OnRoot(TimeNs t, int index, int direction, const PlantOutputs& y) override {
    r_->OnCrossing(t, index, direction, y);
  }

 private:
  TagReaders* r_;
};

class TagPoll final : public SensorTask {
 public:
  explicit TagPoll(TagReaders* r) : r_(r) {}
  void Sample(TimeNs t, const PlantOutputs&, Monitored* m) override {
    r_->Poll(0, t, &m->tags);
  }

 private:
  TagReaders* r_;
};

// A reader 0.6 m ahead of the CG with an elliptic zone of half length
// a = 0.05 m; the vehicle at constant u0 from x = 0: the zone's front edge
// reaches a tag at x_t when 0.6 + a + u0 t = x_t, its rear edge when
// 0.6 - a + u0 t = x_t. The edges are reported at the next 20 ms poll.
TEST(TagReadersTest, EdgesAtTheAnalyticInstantsReportedAtTheNextPoll) {
  FourWheelParams p;
  const double u0 = 0.25;
  p.initial_speed_mps = u0;
  CoSimOptions o;
  o.duration_ns = 20 * kNsPerSec;
  o.stop_when_controllers_done = false;
  o.integrator.rel_tol = 1e-9;
  o.integrator.abs_tol = 1e-11;
  CoSimulator sim(std::make_unique<FourWheelVehicle>(p), o);
  sim.AddController("hold", std::make_unique<HoldSpeed>(u0), 50 * kMs);
  TagReaderParams rp;
  rp.mount_offset_m = Vec2(0.6, 0.0);
  rp.half_length_m = 0.05;
  rp.half_width_m = 0.15;
  rp.poll_period_ns = 20 * kNsPerMs;
  const std::vector<Tag> tags{{7, Vec2(2.0, 0.0)}, {8, Vec2(3.333, 0.05)}};
  TagReaders readers({rp}, tags, 1);
  TagProbe roots(&readers);
  sim.AddRootSource(&roots);
  sim.AddSensor("poll", std::make_unique<TagPoll>(&readers), 20 * kMs);
  ASSERT_TRUE(sim.Run().ok());
  const TagEdges& e = sim.monitored().tags;
  ASSERT_EQ(e.total, 4);
  for (long k = 0; k < 4; ++k) {
    const TagEdge& edge = e.at(k);
    const Tag& tag = tags[k < 2 ? 0 : 1];
    EXPECT_EQ(edge.tag_id, tag.id);
    EXPECT_EQ(edge.entering, k % 2 == 0);
    // Half length along the zone at the tag's lateral offset (ellipse).
    const double dy = tag.position.y() / rp.half_width_m;
    const double half = rp.half_length_m * std::sqrt(1.0 - dy * dy);
    const double x_edge = edge.entering ? 0.6 + half : 0.6 - half;
    const double t_expect = (tag.position.x() - x_edge) / u0;
    EXPECT_NEAR(ToSeconds(edge.edge_ns), t_expect, 1e-6) << k;
    // Reported at the first poll at or after the edge.
    EXPECT_EQ(edge.report_ns % (20 * kMs), 0);
    EXPECT_GE(edge.report_ns, edge.edge_ns);
    EXPECT_LE(edge.report_ns - edge.edge_ns, 20 * kMs);
  }
}

// Records the chassis point and the CG at every located zone edge.
class EdgeRecorder final : public RootSource {
 public:
  explicit EdgeRecorder(TagReaders* r) : r_(r) {}
  int num_roots() const override { return r_->num_roots(); }
  void Roots(const Pose2& pose, double* g) const override { r_->Roots(pose, g); }
  void OnRoot(TimeNs t, int index, int direction, const PlantOutputs& y) override {
    r_->OnCrossing(t, index, direction, y);
    chassis_x.push_back(y.chassis_x_m);
    cg_x.push_back(y.x_m);
  }
  std::vector<double> chassis_x, cg_x;

 private:
  TagReaders* r_;
};

class HoldSpeedAndDispense final : public ControllerTask {
 public:
  HoldSpeedAndDispense(double u, double q) : u_(u), q_(q) {}
  void Step(TimeNs, const Monitored&, Controlled* c) override {
    c->speed_cmd_mps = u_;
    c->dispense_rate_kgps = q_;
  }

 private:
  double u_, q_;
};

// The reader of EdgesAtTheAnalyticInstants..., with a full tank drained at
// 0, 10 and 30 kg/s (the CG moves back in the body by up to 63 mm): the
// reader is mounted on the chassis point, so its zone edges meet the tags
// at the same analytic instants whatever the drain, with the chassis point
// at tag - 0.6 -+ half there, while the CG is behind it by b(0) - b(t)
// (2 to 5 mm at 10 kg/s, more at 30 kg/s).
TEST(TagReadersTest, EdgesAtTheChassisMountedZoneWhateverThePayload) {
  for (const double q : {0.0, 10.0, 30.0}) {
    FourWheelParams p;
    const double u0 = 0.25;
    p.initial_speed_mps = u0;
    p.payload_initial_kg = 600.0;
    CoSimOptions o;
    o.duration_ns = 20 * kNsPerSec;
    o.stop_when_controllers_done = false;
    o.integrator.rel_tol = 1e-9;
    o.integrator.abs_tol = 1e-11;
    CoSimulator sim(std::make_unique<FourWheelVehicle>(p), o);
    sim.AddController("hold", std::make_unique<HoldSpeedAndDispense>(u0, q), 50 * kMs);
    TagReaderParams rp;
    rp.mount_offset_m = Vec2(0.6, 0.0);
    rp.half_length_m = 0.05;
    rp.half_width_m = 0.15;
    rp.poll_period_ns = 20 * kNsPerMs;
    const std::vector<Tag> tags{{7, Vec2(2.0, 0.0)}, {8, Vec2(3.333, 0.05)}};
    TagReaders readers({rp}, tags, 1);
    EdgeRecorder roots(&readers);
    sim.AddRootSource(&roots);
    sim.AddSensor("poll", std::make_unique<TagPoll>(&readers), 20 * kMs);
    ASSERT_TRUE(sim.Run().ok());
    const TagEdges& e = sim.monitored().tags;
    ASSERT_EQ(e.total, 4) << q;
    ASSERT_EQ(roots.chassis_x.size(), 4u) << q;
    for (long k = 0; k < 4; ++k) {
      const TagEdge& edge = e.at(k);
      const Tag& tag = tags[k < 2 ? 0 : 1];
      const double dy = tag.position.y() / rp.half_width_m;
      const double half = rp.half_length_m * std::sqrt(1.0 - dy * dy);
      const double x_edge = edge.entering ? 0.6 + half : 0.6 - half;
      EXPECT_NEAR(ToSeconds(edge.edge_ns), (tag.position.x() - x_edge) / u0, 1e-6)
          << q << " " << k;
      const auto i = static_cast<std::size_t>(k);
      EXPECT_NEAR(roots.chassis_x[i] + x_edge, tag.position.x(), 1e-6) << q << " " << k;
      if (q == 0.0) {
        EXPECT_EQ(roots.cg_x[i], roots.chassis_x[i]) << k;
      } else {
        EXPECT_GT(roots.chassis_x[i] - roots.cg_x[i], 0.002) << q << " " << k;
      }
    }
  }
}

// The same seed gives bit-identical sensor streams; another seed differs.
TEST(SensorStreamsTest, SameSeedSameStream) {
  auto stream = [](std::uint64_t seed) {
    ImuSensor imu(ImuParams{}, seed);
    GnssSensor gnss(GnssParams{}, seed + 1);
    PlantOutputs y;
    y.yaw_rate_radps = 0.1;
    y.x_m = y.chassis_x_m = 1.0;
    ImuMeasurement m;
    GnssMeasurement g;
    std::vector<double> out;
    for (int k = 0; k < 200; ++k) {
      imu.Poll(k * 10 * kMs, y, &m);
      gnss.Poll(k * 10 * kMs, y, &g);
      out.push_back(m.yaw_rate_radps);
      out.push_back(g.x_m);
    }
    return out;
  };
  EXPECT_EQ(stream(5), stream(5));
  EXPECT_NE(stream(5), stream(6));
}

// GNSS latency and outages: a fix taken at t arrives latency later; none
// during an outage.
TEST(GnssTest, LatencyAndOutages) {
  GnssParams p;
  p.timing = {100 * kNsPerMs, 300 * kNsPerMs, 0.0};
  p.noise_m = 0.0;
  p.outages_ns = {{kNsPerSec, 2 * kNsPerSec}};
  GnssSensor g(p, 1);
  GnssMeasurement m;
  PlantOutputs y;
  for (int k = 0; k <= 30; ++k) {
    y.x_m = y.chassis_x_m = 0.1 * k;  // the antenna is on the chassis point
    g.Poll(k * 100 * kMs, y, &m);
    if (k >= 3 && m.valid) {
      const double t = 0.1 * k;
      if (t < 1.3 || t >= 2.3) {
        EXPECT_NEAR(m.x_m, 0.1 * (k - 3), 1e-12) << k;
        EXPECT_EQ(m.stamp_ns, (k - 3) * 100 * kMs);
      } else {
        EXPECT_LT(m.stamp_ns, 1000 * kMs) << k;  // the last fix before
      }
    }
  }
}

// A constant GNSS bias shifts every fix by exactly the bias.
TEST(GnssTest, BiasOffsetsEveryFix) {
  GnssParams p;
  p.noise_m = 0.0;
  p.bias_m = Vec2(0.3, -0.1);
  p.antenna_offset_m = Vec2(0.5, 0.0);
  GnssSensor g(p, 1);
  GnssMeasurement m;
  PlantOutputs y;
  y.x_m = y.chassis_x_m = 2.0;
  y.y_m = y.chassis_y_m = 1.0;
  y.yaw_rad = kPi / 2;  // antenna 0.5 m north of the chassis point
  g.Poll(0, y, &m);
  ASSERT_TRUE(m.valid);
  EXPECT_NEAR(m.x_m, 2.0 + 0.3, 1e-12);
  EXPECT_NEAR(m.y_m, 1.0 + 0.5 - 0.1, 1e-12);
}

}  // namespace
}  // namespace furrow
