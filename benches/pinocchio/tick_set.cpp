// Pinocchio's counterpart of quadbal's tick set (benches/robots.rs) on the robots' original
// URDFs: M (crba), h (nonLinearEffects), the four foot-sphere centres' positions and world-aligned
// Jacobians, and their classical accelerations at zero joint acceleration (dJ v). quadbal's
// tick set also gives chi and chidot v, which Pinocchio has no call for: it does more.
//
//     tick_set ROBOTS_FILE    (benches/pinocchio/robots.py writes it and the models it names;
//                              scripts/bench_pinocchio.sh runs both)
//
// Prints one line per robot: its name and the median time of one tick set in ns, over blocks
// of calls that cycle through 64 random states drawn as benches/robots.rs draws them.

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/serialization.hpp>

namespace pin = pinocchio;

constexpr int kNq = 18;
constexpr int kStates = 64;
constexpr int kCallsPerBlock = 1000;
constexpr int kWarmUpBlocks = 50;
constexpr int kBlocks = 400;

struct Robot {
  std::string name;
  pin::Model model;
  std::array<int, kNq> index;  // quadbal coordinate i is Pinocchio's q[index[i]]
  std::array<pin::FrameIndex, 4> feet;
  std::array<double, kNq> nominal;  // quadbal's order
};

std::vector<Robot> read_robots(const char* path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(std::string("cannot read ") + path);
  std::vector<Robot> robots;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "robot") {
      robots.emplace_back();
      words >> robots.back().name;
    } else if (robots.empty()) {
      throw std::runtime_error(std::string(path) + ": expected 'robot NAME' first");
    } else if (key == "model") {
      std::string file;
      words >> file;
      robots.back().model.loadFromBinary(file);
    } else if (key == "index") {
      for (int& i : robots.back().index) words >> i;
    } else if (key == "feet") {
      for (pin::FrameIndex& f : robots.back().feet) words >> f;
    } else if (key == "nominal") {
      for (double& x : robots.back().nominal) words >> x;
    }
    if (words.fail()) throw std::runtime_error(std::string(path) + ": bad line: " + line);
  }
  for (const Robot& r : robots)
    if (r.model.nq != kNq || r.model.nv != kNq)
      throw std::runtime_error(r.name + ": Pinocchio's model is not 18 dof");
  return robots;
}

struct State {
  Eigen::VectorXd q, v;
};

// As benches/robots.rs: body within 5 cm and 0.2 rad of the stance, joints within 0.2 rad,
// velocities uniform in [-1, 1]; mapped into Pinocchio's coordinate order.
std::vector<State> states(const Robot& r) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<State> out(kStates);
  for (State& s : out) {
    s.q.resize(kNq);
    s.v.resize(kNq);
    for (int i = 0; i < kNq; ++i) {
      const double half_width = i < 3 ? 0.05 : 0.2;
      s.q[r.index[i]] = r.nominal[i] + half_width * unit(rng);
    }
    for (int i = 0; i < kNq; ++i) s.v[r.index[i]] = unit(rng);
  }
  return out;
}

struct Outputs {
  std::array<pin::Data::Matrix6x, 4> jacobians;
  std::array<Eigen::Vector3d, 4> jdot_v;
  Eigen::VectorXd zero;
};

// What one control tick asks of the dynamics. Returns a value of every output so that none of
// the inlined parts can be dropped.
double tick_set(const pin::Model& m, pin::Data& d, const State& s,
                const std::array<pin::FrameIndex, 4>& feet, Outputs& out) {
  pin::crba(m, d, s.q);
  // crba fills the upper triangle only; quadbal's M is the whole matrix.
  d.M.triangularView<Eigen::StrictlyLower>() = d.M.transpose().triangularView<Eigen::StrictlyLower>();
  pin::nonLinearEffects(m, d, s.q, s.v);
  pin::computeJointJacobians(m, d, s.q);
  for (int f = 0; f < 4; ++f)
    pin::getFrameJacobian(m, d, feet[f], pin::LOCAL_WORLD_ALIGNED, out.jacobians[f]);
  pin::forwardKinematics(m, d, s.q, s.v, out.zero);
  for (int f = 0; f < 4; ++f)
    out.jdot_v[f] = pin::getFrameClassicalAcceleration(m, d, feet[f], pin::LOCAL_WORLD_ALIGNED).linear();
  double sum = d.M(kNq - 1, 0) + d.nle[kNq - 1];
  for (int f = 0; f < 4; ++f)
    sum += d.oMf[feet[f]].translation().z() + out.jacobians[f](2, kNq - 1) + out.jdot_v[f].z();
  return sum;
}

double median_ns(const Robot& r) {
  pin::Data d(r.model);
  const std::vector<State> inputs = states(r);
  Outputs out;
  // getFrameJacobian writes only the columns of the foot's supporting joints: zeroed once.
  for (auto& j : out.jacobians) j = pin::Data::Matrix6x::Zero(6, kNq);
  out.zero = Eigen::VectorXd::Zero(kNq);
  volatile double sink = 0.0;
  std::vector<double> per_call;
  per_call.reserve(kBlocks);
  for (int b = 0; b < kWarmUpBlocks + kBlocks; ++b) {
    double sum = 0.0;
    const auto start = std::chrono::steady_clock::now();
    for (int c = 0; c < kCallsPerBlock; ++c)
      sum += tick_set(r.model, d, inputs[c & (kStates - 1)], r.feet, out);
    const auto stop = std::chrono::steady_clock::now();
    sink = sink + sum;
    if (b >= kWarmUpBlocks)
      per_call.push_back(std::chrono::duration<double, std::nano>(stop - start).count() /
                         kCallsPerBlock);
  }
  std::nth_element(per_call.begin(), per_call.begin() + kBlocks / 2, per_call.end());
  return per_call[kBlocks / 2];
}

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: tick_set ROBOTS_FILE\n";
    return 2;
  }
  try {
    std::printf("# Pinocchio %s, median of %d blocks of %d tick sets\n", PINOCCHIO_VERSION,
                kBlocks, kCallsPerBlock);
    std::printf("# robot median_ns\n");
    for (const Robot& r : read_robots(argv[1])) {
      std::printf("%s %.1f\n", r.name.c_str(), median_ns(r));
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::cerr << "tick_set: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
