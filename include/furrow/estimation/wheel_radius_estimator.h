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

#include <deque>
#include <string>
#include <vector>

namespace furrow {

/// One distance between two zone edges.
struct EdgeDistance {
  double distance_m = 0.0;  ///< d_i from the reader geometry.
  double counts = 0.0;      ///< n_i, mean of both rear encoders.
  double time_s = 0.0;      ///< t_i.
};

/// The edge times and encoder counts of one tag's pass under both readers.
struct TagPass {
  int tag_id = 0;
  double a_in_s = 0, a_out_s = 0, b_in_s = 0, b_out_s = 0;      ///< Edge times.
  double a_in_n = 0, a_out_n = 0, b_in_n = 0, b_out_n = 0;      ///< Counts.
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

/// Options of WheelRadiusEstimator (plain struct; defaults commented).
struct WheelRadiusOptions {
  int window_passes = 5;          ///< Passes kept, >= 1.
  /// Robust loss scale: Cauchy loss on each pass's whitened residuals with
  /// this scale (in standard deviations); 0 for plain least squares.
  double cauchy_scale = 3.0;
  double edge_sigma_m = 0.002;    ///< sigma_e, position error of one
                                  ///< edge (quantisation, timing), > 0.
  double prior_radius_m = 0.0;    ///< Prior mean; ignored when sigma is 0.
  double prior_sigma_m = 0.0;     ///< Prior std. dev. (0: no prior).

  bool IsValid(std::string* error) const;

  friend bool operator==(const WheelRadiusOptions&, const WheelRadiusOptions&) = default;
};

/// The estimate over the window.
struct RadiusEstimate {
  bool valid = false;
  double radius_m = 0.0;
  double sigma_m = 0.0;     ///< From the covariance of the solution.
  double speed_mps = 0.0;   ///< From the latest pass.
  int passes = 0;           ///< Passes in the window.
};

/// Sliding-window Ceres estimate of the rolling radius.
class WheelRadiusEstimator {
 public:
  WheelRadiusEstimator(const DualReaderGeometry& geometry,
                       const WheelRadiusOptions& options);
  /// Adds a pass and re-solves; returns the new estimate.
  RadiusEstimate AddPass(const TagPass& pass);
  const RadiusEstimate& estimate() const { return est_; }

 private:
  DualReaderGeometry g_;
  WheelRadiusOptions o_;
  std::deque<std::vector<EdgeDistance>> window_;
  RadiusEstimate est_;
};

}  // namespace furrow
