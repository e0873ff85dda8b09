#pragma once
/// @file
/// Online effective rolling radius from dual tag readers (the thesis'
/// invention): two readers a known distance D apart along the driving
/// direction read the same tag; the distances the vehicle travels between
/// their zone edges are known from the geometry, the wheel encoders count
/// the revolutions in between, and d = 2 pi R G / G_o gives R.
///
/// One pass (reader A ahead of reader B by D = x_A - x_B > 0, zone half
/// lengths a_A and a_B along the body x axis, the tag on the readers' axis,
/// driving forward): the tag meets the zones' edges in the order A-in, A-out,
/// B-in, B-out, and the distances travelled between them are
///   in-in   A_in  -> B_in : D + a_A - a_B
///   out-out A_out -> B_out: D - a_A + a_B
///   in-out  A_in  -> B_out: D + a_A + a_B
///   out-in  A_out -> B_in : D - a_A - a_B
/// each with the encoder counts n_i (mean of the two rear wheels) and the
/// time t_i between the two edges.
///
/// Closed-form least squares for one pass (the printed thesis formula has
/// units of 1/m; this is derived from the model): with k = 2 pi / G_o,
/// minimising sum_i (d_i - k R n_i)^2 over R gives
///   R = sum_i d_i n_i / (k sum_i n_i^2).
/// Speed from the passage times, by least squares on d_i = v t_i:
///   v = sum_i d_i t_i / sum_i t_i^2.
///
/// The window estimate (Ceres): each pass's four distances come from only
/// four edges, and in-in + out-out = in-out + out-in, so they are
/// correlated and one is redundant. Each pass contributes the residuals of
/// in-in, out-out and in-out, r = d - k R n, whitened by the Cholesky factor
/// of their covariance sigma_e^2 C C^T (C the edge-difference matrix, sigma_e
/// the position error of one edge: count quantisation and edge timing), so
/// that the reported standard deviation is right.
///
/// Following the load (load_model kLinear, the default): the effective
/// rolling radius of a loaded tyre is R_e = R_u - F_z / (3 k_z) (the
/// thesis' R_e(F_z), k_z the tyre's vertical stiffness), and at rest the
/// rear wheel load is linear in the payload m (F_z = F_z0 + m g (L - x_p) /
/// (2 L), x_p the payload's CG ahead of the rear axle, L the wheelbase), so
///   R(m) = R_0 + k_m m,   k_m = dR/dm = -g (L - x_p) / (6 L k_z)   [m/kg].
/// Each distance i of a pass carries m_i, the payload the controller booked
/// at its two edges (their mean: at a constant speed and drain R changes
/// linearly over the distance, and the counts see its mean to second
/// order). The window fits the two parameters (R_ref, k_m) of
///   R(m) = R_ref + k_m (m - m_ref),   m_ref = the mean of the window's m_i,
/// i.e. residuals W (d - k n_i (R_ref + k_m (m_i - m_ref))), with a Gaussian
/// prior (k_m - k_prior) / sigma_k on k_m, and predicts at the current
/// payload m:
///   R(m) = R_ref + k_m (m - m_ref),
///   sigma_R(m)^2 = J P J^T,   J = [1, m - m_ref],
/// P the 2x2 covariance of (R_ref, k_m). When the window's payload barely
/// changes (a constant load, or one pass), the data do not determine k_m:
/// the prior keeps the problem well posed, k_m stays near k_prior, and the
/// prediction's sigma grows with |m - m_ref| by the prior's sigma_k; near
/// m_ref it is the one-parameter fit's. kConstant is the one-parameter
/// window of the last passes (R(m) = R_ref), which lags a radius that
/// grows quickly.

#include <deque>
#include <string>
#include <vector>

namespace furrow {

/// One distance between two zone edges.
struct EdgeDistance {
  double distance_m = 0.0;  ///< d_i from the reader geometry.
  double counts = 0.0;      ///< n_i, mean of both rear encoders.
  double time_s = 0.0;      ///< t_i.
  double payload_kg = 0.0;  ///< m_i, the mean of its two edges' payloads.
};

/// The edge times, encoder counts and booked payloads of one tag's pass
/// under both readers.
struct TagPass {
  int tag_id = 0;
  double a_in_s = 0, a_out_s = 0, b_in_s = 0, b_out_s = 0;      ///< Edge times.
  double a_in_n = 0, a_out_n = 0, b_in_n = 0, b_out_n = 0;      ///< Counts.
  /// The payload the controller believed it carried at each edge (kg);
  /// 0 throughout for a constant load.
  double a_in_kg = 0, a_out_kg = 0, b_in_kg = 0, b_out_kg = 0;
};

/// The reader geometry.
struct DualReaderGeometry {
  double spacing_m = 0.9;        ///< D = x_A - x_B, > 0.
  double a_half_length_m = 0.05; ///< a_A.
  double b_half_length_m = 0.05; ///< a_B.
  int counts_per_revolution = 1024;  ///< G_o.
};

/// The four distances of a pass (see the file comment).
std::vector<EdgeDistance> PassDistances(const TagPass& pass,
                                        const DualReaderGeometry& g);

/// Closed-form radius of one pass (see the file comment).
double ClosedFormRadius(const std::vector<EdgeDistance>& d, int counts_per_rev);

/// Speed from the passage times (see the file comment).
double PassSpeed(const std::vector<EdgeDistance>& d);

/// How the window's radius depends on the payload (see the file comment).
enum class RadiusLoadModel {
  kConstant,  ///< R(m) = R_ref: one parameter over the window.
  kLinear,    ///< R(m) = R_ref + k_m (m - m_ref): follows the booked load.
};

/// Options of WheelRadiusEstimator (plain struct; defaults commented).
struct WheelRadiusOptions {
  int window_passes = 5;          ///< Passes kept, >= 1.
  /// Robust loss scale: Cauchy loss on each pass's whitened residuals with
  /// this scale (in standard deviations); 0 for plain least squares.
  double cauchy_scale = 3.0;
  double edge_sigma_m = 0.002;    ///< sigma_e, position error of one
                                  ///< edge (quantisation, timing), > 0.
  double prior_radius_m = 0.0;    ///< Prior mean; ignored when sigma is 0.
  double prior_sigma_m = 0.0;     ///< Prior std. dev. (0: no prior); on
                                  ///< R_ref for kLinear.
  RadiusLoadModel load_model = RadiusLoadModel::kLinear;
  /// kLinear: prior mean k_prior of the load sensitivity k_m = dR/dm
  /// (m/kg; negative: the radius shrinks under load), finite.
  double load_sensitivity_prior_m_per_kg = 0.0;
  /// kLinear: prior std. dev. sigma_k of k_m (m/kg), > 0. The default,
  /// 1e-4 m/kg, is a 60 mm change over 600 kg: wider than the thesis'
  /// stiffest-to-softest tyres (1 to 40 mm over 600 kg), so the data decide
  /// wherever the payload changes over the window.
  double load_sensitivity_sigma_m_per_kg = 1e-4;

  bool IsValid(std::string* error) const;

  friend bool operator==(const WheelRadiusOptions&, const WheelRadiusOptions&) = default;
};

/// The estimate over the window, at one payload.
struct RadiusEstimate {
  bool valid = false;
  double radius_m = 0.0;    ///< R(payload_kg) (see the file comment).
  double sigma_m = 0.0;     ///< sigma_R(payload_kg), from the covariance.
  double speed_mps = 0.0;   ///< From the latest pass.
  int passes = 0;           ///< Passes in the window.
  double payload_kg = 0.0;  ///< m the radius is predicted at.
  /// The window's fit: R_ref at m_ref, k_m, and their covariance
  /// [var R_ref, cov; cov, var k_m] (k_m and its entries 0 for kConstant).
  double reference_radius_m = 0.0;
  double reference_payload_kg = 0.0;
  double load_sensitivity_m_per_kg = 0.0;
  double var_reference_m2 = 0.0;
  double cov_reference_sensitivity_m2_per_kg = 0.0;
  double var_sensitivity_m2_per_kg2 = 0.0;
};

/// Sliding-window Ceres estimate of the rolling radius.
class WheelRadiusEstimator {
 public:
  WheelRadiusEstimator(const DualReaderGeometry& geometry,
                       const WheelRadiusOptions& options);
  /// Adds a pass and re-solves; returns the new estimate at the pass's
  /// payload (the mean of its four edges').
  RadiusEstimate AddPass(const TagPass& pass);
  /// The latest estimate (at the latest pass's payload).
  const RadiusEstimate& estimate() const { return est_; }
  /// The window's fit predicted at payload m (kg): R(m) and sigma_R(m) of
  /// the file comment; the estimate() itself for kConstant. Not valid
  /// before the first pass.
  RadiusEstimate Predict(double payload_kg) const;

 private:
  DualReaderGeometry g_;
  WheelRadiusOptions o_;
  std::deque<std::vector<EdgeDistance>> window_;
  RadiusEstimate est_;
};

}  // namespace furrow
