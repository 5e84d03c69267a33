// Pinocchio 4 side of the peer comparison (benches/peers/run.sh): the same robots, the same
// states (SplitMix64, seed shared with benches/peers.rs) and the same timing loop (median of
// 31 batches), printing "pinocchio <name> <median ns>". Header-only use of Pinocchio, built with
// -O3 -march=native against the libpinocchio and cmeel-eigen wheels' headers. The models are
// the ones Pinocchio's URDF parser builds, passed through dump_pinocchio_model.py so that no
// precompiled (differently aligned) Pinocchio library is linked.
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/spatial.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace pin = pinocchio;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

struct SplitMix {
  uint64_t s;
  uint64_t next() {
    s += 0x9E3779B97F4A7C15ULL;
    uint64_t z = s;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * double(next() >> 11) / double(1ULL << 53); }
};

constexpr int kStates = 64;
constexpr int kBatches = 31;

template <class F>
double median_ns(F f, int per_batch) {
  for (int i = 0; i < per_batch; ++i) f(i % kStates);
  std::vector<double> t(kBatches);
  for (int b = 0; b < kBatches; ++b) {
    auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < per_batch; ++i) f(i % kStates);
    auto t1 = std::chrono::steady_clock::now();
    t[b] = std::chrono::duration<double, std::nano>(t1 - t0).count() / per_batch;
  }
  std::sort(t.begin(), t.end());
  return t[kBatches / 2];
}

struct States {
  std::vector<VectorXd> q, v, a, tau;
};

// Joint angles in [-1, 1], rates and accelerations in [-1, 1], torques in [-5, 5]; for a
// floating base the base twist (6) comes first in v, a, tau, as in orbhls.
States make_states(int nq, int nv_base) {
  SplitMix rng{20261213};
  States s;
  for (int k = 0; k < kStates; ++k) {
    VectorXd q(nq), v(nq + nv_base), a(nq + nv_base), tau(nq + nv_base);
    for (int i = 0; i < nq; ++i) q[i] = rng.uniform(-1, 1);
    for (int i = 0; i < nq + nv_base; ++i) v[i] = rng.uniform(-1, 1);
    for (int i = 0; i < nq + nv_base; ++i) a[i] = rng.uniform(-1, 1);
    for (int i = 0; i < nq + nv_base; ++i) tau[i] = rng.uniform(-5, 5);
    s.q.push_back(q), s.v.push_back(v), s.a.push_back(a), s.tau.push_back(tau);
  }
  return s;
}

VectorXd floating_q(const VectorXd& arm) {
  VectorXd q(7 + arm.size());
  q << 0, 0, 0, 0, 0, 0, 1, arm;
  return q;
}

void bench_model(const char* label, const pin::Model& model, const States& s, bool floating) {
  pin::Data data(model);
  std::vector<VectorXd> q;
  for (auto& qa : s.q) q.push_back(floating ? floating_q(qa) : qa);
  auto tool = model.getFrameId("tool");
  MatrixXd J = MatrixXd::Zero(6, model.nv);
  const int n = 20000;
  auto report = [&](const char* name, double ns) { std::printf("pinocchio %s/%s %.1f\n", label, name, ns); };
  report("rnea", median_ns([&](int i) { pin::rnea(model, data, q[i], s.v[i], s.a[i]); }, n));
  report("crba", median_ns([&](int i) { pin::crba(model, data, q[i]); }, n));
  report("aba", median_ns([&](int i) { pin::aba(model, data, q[i], s.v[i], s.tau[i]); }, n));
  report("frame_jacobian", median_ns([&](int i) { pin::computeFrameJacobian(model, data, q[i], tool, pin::LOCAL, J); }, n));
}

// The M1 step of orbhls written with Pinocchio calls: decoupling of the orbital robot, q̈*,
// Theorem 1 on the fixed-base OGFM, and the momentum-map integration.
struct M1Pinocchio {
  const pin::Model& orb;
  const pin::Model& ogfm;
  pin::Data od, fd;
  pin::FrameIndex tool_o, tool_f;
  int n;
  MatrixXd Jo, Jf, Al, Lambda, Jg;
  Eigen::LLT<Matrix6d> llt_b;
  Eigen::LLT<MatrixXd> llt_l;
  VectorXd qf, v, bq, rhs, qdd, tau1;
  pin::SE3 g_b = pin::SE3::Identity();
  pin::Force jm = pin::Force::Zero();

  M1Pinocchio(const pin::Model& o, const pin::Model& f)
      : orb(o), ogfm(f), od(o), fd(f), tool_o(o.getFrameId("tool")), tool_f(f.getFrameId("tool")), n(f.nv),
        Jo(MatrixXd::Zero(6, o.nv)), Jf(MatrixXd::Zero(6, f.nv)), Al(6, n), Lambda(n, n), Jg(6, n), llt_l(n),
        qf(o.nq), v(o.nv), bq(n), rhs(n), qdd(n), tau1(n) {}

  void step(const VectorXd& q, const VectorXd& qd, const VectorXd& tau_hat, const Vector6d& fe, double dt) {
    qf << 0, 0, 0, 0, 0, 0, 1, q;
    pin::crba(orb, od, qf);
    od.M.triangularView<Eigen::StrictlyLower>() = od.M.transpose().triangularView<Eigen::StrictlyLower>();
    llt_b.compute(od.M.topLeftCorner<6, 6>());
    Al = llt_b.solve(od.M.topRightCorner(6, n));
    Lambda = od.M.bottomRightCorner(n, n);
    Lambda.noalias() -= od.M.topRightCorner(6, n).transpose() * Al;
    llt_l.compute(Lambda);
    Vector6d p = g_b.actInv(jm).toVector();
    Vector6d vb = llt_b.solve(p);
    vb.noalias() -= Al * qd;
    v << vb, qd;
    pin::nonLinearEffects(orb, od, qf, v);  // the orbital model has no gravity
    pin::computeFrameJacobian(orb, od, qf, tool_o, pin::LOCAL, Jo);
    bq = od.nle.tail(n);
    bq.noalias() -= Al.transpose() * od.nle.head<6>();
    Jg = Jo.rightCols(n);
    Jg.noalias() -= Jo.leftCols<6>() * Al;
    rhs = tau_hat - bq;
    rhs.noalias() += Jg.transpose() * fe;
    qdd = llt_l.solve(rhs);
    pin::rnea(ogfm, fd, q, qd, qdd);
    pin::computeFrameJacobian(ogfm, fd, q, tool_f, pin::LOCAL, Jf);
    tau1 = fd.tau;
    tau1.noalias() -= Jf.transpose() * fe;
    Vector6d wb = Jo.leftCols<6>().transpose() * fe;
    pin::SE3 g_mid = g_b * pin::exp6(pin::Motion(vb * (0.5 * dt)));
    jm += g_mid.act(pin::Force(wb)) * dt;
    g_b = g_b * pin::exp6(pin::Motion(vb * dt));
  }
};


// Rebuilds a model written by dump_pinocchio_model.py.
pin::Model load_model(const char* path) {
  std::ifstream in(path);
  pin::Model model;
  std::string line;
  int count = 0;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag, kind;
    ls >> tag;
    double r[9], p[3];
    if (tag == "joint") {
      int parent;
      double axis[3], m, c[3], i[6];
      ls >> kind >> parent;
      for (double& x : axis) ls >> x;
      for (double& x : r) ls >> x;
      for (double& x : p) ls >> x;
      ls >> m;
      for (double& x : c) ls >> x;
      for (double& x : i) ls >> x;
      Eigen::Matrix3d rot;
      rot << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
      pin::SE3 placement(rot, Eigen::Vector3d(p[0], p[1], p[2]));
      std::string name = "j" + std::to_string(++count);
      pin::JointIndex id;
      if (kind == "JointModelFreeFlyer") id = model.addJoint(parent, pin::JointModelFreeFlyer(), placement, name);
      else if (kind == "JointModelRX") id = model.addJoint(parent, pin::JointModelRX(), placement, name);
      else if (kind == "JointModelRY") id = model.addJoint(parent, pin::JointModelRY(), placement, name);
      else if (kind == "JointModelRZ") id = model.addJoint(parent, pin::JointModelRZ(), placement, name);
      else if (kind == "JointModelRevoluteUnaligned")
        id = model.addJoint(parent, pin::JointModelRevoluteUnaligned(axis[0], axis[1], axis[2]), placement, name);
      else {
        std::fprintf(stderr, "unsupported joint %s\n", kind.c_str());
        std::exit(2);
      }
      model.addJointFrame(id);
      model.appendBodyToJoint(id, pin::Inertia(m, Eigen::Vector3d(c[0], c[1], c[2]), pin::Symmetric3(i[0], i[1], i[2], i[3], i[4], i[5])));
      model.addBodyFrame("body_" + name, id);
    } else if (tag == "frame") {
      std::string name;
      int parent;
      ls >> name >> parent;
      for (double& x : r) ls >> x;
      for (double& x : p) ls >> x;
      Eigen::Matrix3d rot;
      rot << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
      model.addFrame(pin::Frame(name, parent, pin::SE3(rot, Eigen::Vector3d(p[0], p[1], p[2])), pin::OP_FRAME));
    }
  }
  return model;
}

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s lwr4_fixed.txt orbital_lwr4_floating.txt\n", argv[0]);
    return 2;
  }
  pin::Model fixed = load_model(argv[1]);
  pin::Model floating = load_model(argv[2]);
  fixed.gravity.linear(Eigen::Vector3d(0, 0, -9.81));
  floating.gravity.linear(Eigen::Vector3d(0, 0, -9.81));
  bench_model("lwr4_fixed", fixed, make_states(7, 0), false);
  bench_model("lwr4_floating", floating, make_states(7, 6), true);
  pin::Model orbital = floating;
  orbital.gravity.setZero();
  M1Pinocchio m1(orbital, fixed);
  States s = make_states(7, 0);
  Vector6d fe;
  fe << 1, 2, 3, 0, 0, 0;
  std::printf("pinocchio hls/m1_step %.1f\n",
              median_ns([&](int i) { m1.step(s.q[i], s.v[i], s.tau[i], fe, 1e-3); }, 5000));
  return 0;
}
