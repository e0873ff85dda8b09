#include "furrow/plant/arm_plant.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "furrow/core/error.h"

namespace furrow {

ArmedPlant::ArmedPlant(std::unique_ptr<Plant> vehicle, const std::vector<ArmChain>& arms)
    : vehicle_(std::move(vehicle)) {
  if (arms.empty() || arms.size() > static_cast<std::size_t>(kMaxArms)) {
    throw ArgumentError("arms: " + std::to_string(arms.size()) + " arms; expected 1 or " +
                        std::to_string(kMaxArms));
  }
  num_arms_ = static_cast<int>(arms.size());
  for (int a = 0; a < num_arms_; ++a) {
    for (int k = 0; k < 2; ++k) {
      const ArmJoint& j = arms[static_cast<std::size_t>(a)].joints[static_cast<std::size_t>(k)];
      if (!(j.max_velocity > 0.0) || !std::isfinite(j.max_velocity)) {
        throw ArgumentError("arm joint '" + j.name + "': max_velocity " +
                            std::to_string(j.max_velocity) + "; expected finite and > 0");
      }
      if (!(j.max_acceleration > 0.0) || !std::isfinite(j.max_acceleration)) {
        throw ArgumentError("arm joint '" + j.name + "': max_acceleration " +
                            std::to_string(j.max_acceleration) + "; expected finite and > 0");
      }
      if (!j.Within(0.0)) {
        throw ArgumentError("arm joint '" + j.name + "': limits [" + std::to_string(j.lower) +
                            ", " + std::to_string(j.upper) +
                            "] exclude 0, the folded position it starts in");
      }
      const auto i = static_cast<std::size_t>(2 * a + k);
      lower_[i] = j.lower;
      upper_[i] = j.upper;
      joints_.emplace_back(0.0, j.max_velocity, j.max_acceleration);
    }
  }
}

void ArmedPlant::SetInputsAt(double t_s, const Controlled& u) {
  vehicle_->SetInputs(u);
  last_input_t_s_ = t_s;
  for (int a = 0; a < num_arms_; ++a) {
    for (int k = 0; k < 2; ++k) {
      const auto i = static_cast<std::size_t>(2 * a + k);
      double target = ArmJointCommand(u, a, k);
      if (!std::isfinite(target)) continue;  // a broken command moves nothing
      target = std::clamp(target, lower_[i], upper_[i]);
      if (target != joints_[i].target()) joints_[i].Command(t_s, target);
    }
  }
}

JointState ArmedPlant::Joint(int arm, int joint, double t_s) const {
  return joints_[static_cast<std::size_t>(2 * arm + joint)].At(t_s);
}

void ArmedPlant::Outputs(double t_s, const double* x, PlantOutputs* y) const {
  vehicle_->Outputs(t_s, x, y);
  for (std::size_t i = 0; i < joints_.size(); ++i) y->arm_q[i] = joints_[i].At(t_s).q;
}

}  // namespace furrow
