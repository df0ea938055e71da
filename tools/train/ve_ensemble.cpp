#include "tools/train/ve_ensemble.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace imb::train {

bool held_out_step(std::int64_t real_step, double share) {
  if (share <= 0) return false;
  std::uint64_t x = static_cast<std::uint64_t>(real_step) + 0x9e3779b97f4a7c15ULL;  // splitmix64
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return static_cast<double>(x >> 11) * 0x1p-53 < share;
}

double quantile_at_least(std::vector<double>& values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto n = static_cast<double>(values.size());
  const auto rank = static_cast<std::size_t>(std::max(1.0, std::ceil(q * n - 1e-9))) - 1;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(rank), values.end());
  return values[rank];
}

VeCalibration calibrate_disagreement(const std::vector<std::vector<double>>& error,
                                     const std::vector<std::vector<double>>& disagreement,
                                     const std::vector<float>& delta_scale, int members) {
  if (error.size() != disagreement.size()) throw std::logic_error("calibrate_disagreement: sizes differ");
  VeCalibration c;
  c.members = members;
  c.transitions = static_cast<int>(error.size());
  const std::size_t dim = delta_scale.size();
  c.factor.assign(dim, 0.0);
  c.error_p99.assign(dim, 0.0);
  c.error_p999.assign(dim, 0.0);
  if (error.empty()) return c;
  const double inf = std::numeric_limits<double>::infinity();
  auto ratio = [&](double e, double d) { return d > 0 ? e / d : (e > 0 ? inf : 0.0); };
  std::vector<double> r(error.size()), all(error.size(), 0.0), e(error.size());
  for (std::size_t k = 0; k < dim; ++k) {
    for (std::size_t i = 0; i < error.size(); ++i) {
      r[i] = ratio(error[i][k], disagreement[i][k]);
      all[i] = std::max(all[i], r[i]);
      e[i] = error[i][k];
    }
    c.factor[k] = quantile_at_least(r, c.quantile);
    c.error_p99[k] = quantile_at_least(e, 0.99) / delta_scale[k];
    c.error_p999[k] = quantile_at_least(e, 0.999) / delta_scale[k];
  }
  c.factor_all = quantile_at_least(all, c.quantile);
  return c;
}

VeEnsemble::VeEnsemble(const VeParams& p, const ObsNormaliser& norm, std::mt19937_64& init_rng,
                       std::vector<std::mt19937_64> member_init, std::vector<std::mt19937_64> member_batch)
    : batch_rng_(std::move(member_batch)) {
  if (batch_rng_.size() != member_init.size()) throw std::logic_error("VeEnsemble: one batch stream per member");
  members_.push_back(std::make_unique<VirtualEnv>(p, norm, init_rng));
  for (auto& rng : member_init) members_.push_back(std::make_unique<VirtualEnv>(p, norm, rng));
}

double VeEnsemble::train(const ReplayBuffer& buf, const ObsNormaliser& norm, std::mt19937_64& rng0, int batch,
                         int steps) {
  batch_.resize(batch, buf.dim());
  double sum = 0;
  for (int m = 0; m < size(); ++m) {
    std::mt19937_64& rng = m == 0 ? rng0 : batch_rng_[static_cast<std::size_t>(m - 1)];
    double loss = 0;
    for (int i = 0; i < steps; ++i) {
      batch_.simulated = 0;
      batch_.validation = 0;
      sample_training_into(buf, norm, rng, 0, batch, batch_, pool_);
      loss = members_[static_cast<std::size_t>(m)]->train_step(batch_);
    }
    sum += loss;
  }
  return sum / size();
}

void VeEnsemble::set_pool(WorkerPool* pool) {
  pool_ = pool;
  for (auto& m : members_) m->set_pool(pool);
}

VeEnsemble::Step VeEnsemble::step(const Obs& s, double action, std::mt19937_64& rng) const {
  if (size() == 1) return {members_[0]->predict(s, action), 0.0};
  std::vector<std::array<float, kMaxObsDim>> d(members_.size());
  for (std::size_t m = 0; m < members_.size(); ++m) members_[m]->predict_delta(s, action, d[m].data());
  double worst = 0;
  for (std::size_t k = 0; k < static_cast<std::size_t>(dim()); ++k) {
    double mean = 0, sq = 0;
    for (const auto& x : d) mean += x[k];
    mean /= static_cast<double>(d.size());
    for (const auto& x : d) sq += (x[k] - mean) * (x[k] - mean);
    worst = std::max(worst, std::sqrt(sq / static_cast<double>(d.size())));
  }
  std::uniform_int_distribution<std::size_t> pick(0, members_.size() - 1);
  const std::size_t m = pick(rng);
  return {members_[m]->advance(s, d[m].data()), worst};
}

std::vector<double> VeEnsemble::validation_errors(const Batch& b) {
  std::vector<double> out;
  for (auto& m : members_) out.push_back(m->loss(b));
  return out;
}

VeCalibration VeEnsemble::calibrate(const Batch& b) {
  const int n = b.size();
  const int dim = this->dim();
  Matrix truth;
  members_[0]->true_delta(b, truth);
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(dim, n), sq = Eigen::MatrixXd::Zero(dim, n);
  for (auto& m : members_) {
    const Eigen::MatrixXd p = m->predict_delta(b).cast<double>();
    sum += p;
    sq += p.cwiseProduct(p);
  }
  const double k_inv = 1.0 / size();
  std::vector<std::vector<double>> err(static_cast<std::size_t>(n), std::vector<double>(static_cast<std::size_t>(dim))),
      dis = err;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < dim; ++k) {
      const double mean = sum(k, i) * k_inv;
      err[static_cast<std::size_t>(i)][k] = std::abs(mean - static_cast<double>(truth(k, i)));
      dis[static_cast<std::size_t>(i)][k] = std::sqrt(std::max(0.0, sq(k, i) * k_inv - mean * mean));
    }
  return calibrate_disagreement(err, dis, members_[0]->params().delta_scale, size());
}

std::int64_t VeEnsemble::trained_samples() const {
  std::int64_t n = 0;
  for (const auto& m : members_) n += m->trained_samples();
  return n;
}

std::int64_t VeEnsemble::trained_simulated_samples() const {
  std::int64_t n = 0;
  for (const auto& m : members_) n += m->trained_simulated_samples();
  return n;
}

}  // namespace imb::train
