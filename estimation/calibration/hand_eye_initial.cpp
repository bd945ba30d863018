#include "estimation/calibration/hand_eye_initial.hpp"

#include <algorithm>

#include <opencv2/core/eigen.hpp>

namespace deckloc::est::calib {

// cv::calibrateHandEye takes absolute poses: for each station k the gripper pose T_base_gripper(k)
// ("gripper2base") and the calibration target seen from the camera T_cam_target(k)
// ("target2cam"), and returns X' = T_gripper_cam ("cam2gripper"). For any two stations i, j it
// uses (T_bg(j)^-1 T_bg(i)) X' = X' (T_ct(j) T_ct(i)^-1).
//
// Our pairs are relative motions with A_k X = X B_k, X = T_camera_lidar. Chain them into
// pseudo-absolute poses C_0 = L_0 = I, C_{k+1} = C_k A_k, L_{k+1} = L_k B_k; then for i < j
//   C_j^-1 C_i = (A_i ... A_{j-1})^-1 and L_j^-1 L_i = (B_i ... B_{j-1})^-1,
// and from A_k X = X B_k for each k, (A_i ... A_{j-1}) X = X (B_i ... B_{j-1}), so its inverse
// C_j^-1 C_i X = X L_j^-1 L_i holds too. That is OpenCV's equation with gripper = camera,
// OpenCV's camera = lidar, T_bg(k) = C_k ("gripper2base") and T_ct(k) = L_k^-1 ("target2cam"),
// and X' = T_camera_lidar = X. Chaining any subset of valid pairs keeps this exact (products of
// valid pairs are valid), so small-rotation pairs are simply left out of the chain, and a station
// need not be placed after every motion. Chaining
// accumulates the odometry noise and spreads a bad pair over every station after it; the robust
// refinement that follows works on the individual pairs.
std::optional<Isometry3> initial_hand_eye(const std::vector<MotionPair>& pairs, const HandEyeConfig& config) {
  std::vector<cv::Mat> R_gripper2base, t_gripper2base, R_target2cam, t_target2cam;
  Isometry3 C = Isometry3::Identity(), L = Isometry3::Identity();
  auto add_station = [&]() {
    cv::Mat R, t;
    const Eigen::Matrix3d Rc = C.linear();
    const Eigen::Vector3d tc = C.translation();
    cv::eigen2cv(Rc, R);
    cv::eigen2cv(tc, t);
    R_gripper2base.push_back(R);
    t_gripper2base.push_back(t);
    const Isometry3 L_inv = L.inverse();
    const Eigen::Matrix3d Rl = L_inv.linear();
    const Eigen::Vector3d tl = L_inv.translation();
    cv::Mat R2, t2;
    cv::eigen2cv(Rl, R2);
    cv::eigen2cv(tl, t2);
    R_target2cam.push_back(R2);
    t_target2cam.push_back(t2);
  };
  std::vector<const MotionPair*> rotating;
  for (const MotionPair& p : pairs) {
    if (rotation_angle(p.A_camera) >= config.min_initial_rotation_rad &&
        rotation_angle(p.B_lidar) >= config.min_initial_rotation_rad) {
      rotating.push_back(&p);
    }
  }
  // A station every `stride` motions of the chain, so at most max_initial_stations of them.
  const std::size_t max_motions = static_cast<std::size_t>(std::max(2, config.max_initial_stations - 1));
  const std::size_t stride = (rotating.size() + max_motions - 1) / max_motions;
  add_station();
  for (std::size_t k = 0; k < rotating.size(); ++k) {
    C = C * rotating[k]->A_camera;
    L = L * rotating[k]->B_lidar;
    if ((k + 1) % stride == 0 || k + 1 == rotating.size()) add_station();
  }
  if (R_gripper2base.size() < 3) return std::nullopt;  // two motions at least
  cv::Mat R_out, t_out;
  try {
    cv::calibrateHandEye(R_gripper2base, t_gripper2base, R_target2cam, t_target2cam, R_out, t_out,
                         config.initial_method);
  } catch (const cv::Exception&) {
    return std::nullopt;
  }
  if (R_out.empty() || t_out.empty() || !cv::checkRange(R_out) || !cv::checkRange(t_out)) return std::nullopt;
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  cv::cv2eigen(R_out, R);
  cv::cv2eigen(t_out, t);
  Isometry3 X = Isometry3::Identity();
  X.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
  X.translation() = t;
  return X;
}

}  // namespace deckloc::est::calib
