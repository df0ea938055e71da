// run_ve_fit: log -> training, validation and calibration splits -> VE
// ensemble, each member annealed and stopped at its best validation k-step
// error -> the best member into the blob with its calibrated bound, and the
// held-out errors reported.
#include "tools/train/ve_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/blob/blob_codec.hpp"
#include "tools/blob/core_inference.hpp"
#include "tools/blob/plant_check.hpp"
#include "tools/common/cli_error.hpp"
#include "tools/common/input_file.hpp"
#include "tools/common/sha256.hpp"
#include "tools/train/export_blob.hpp"
#include "tools/train/train_config.hpp"
#include "tools/train/train_plant.hpp"
#include "tools/train/ve_bound.hpp"
#include "tools/train/ve_ensemble.hpp"
#include "tools/train/ve_fit_data.hpp"

namespace imb::train {
namespace {

constexpr double kPi = 3.14159265358979323846;

Transition transition_of(const LoggedStep& s) {
  Transition t{};
  for (std::size_t k = 0; k < s.s.size(); ++k) {
    t.obs[k] = s.s[k];
    t.next_obs[k] = s.next[k];
  }
  t.action = s.action;
  t.validation = s.split != Split::train;
  return t;
}

PredictRows host_predictor(const VirtualEnv& ve) {
  return [&ve](const std::vector<std::vector<float>>& rows) {
    std::vector<LoggedState> out(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      Obs s{};
      for (int k = 0; k < ve.dim(); ++k) s[static_cast<std::size_t>(k)] = rows[i][static_cast<std::size_t>(k)];
      const Obs n = ve.predict(s, rows[i][static_cast<std::size_t>(ve.dim())]);
      for (int k = 0; k < ve.dim(); ++k) out[i].push_back(static_cast<float>(n[static_cast<std::size_t>(k)]));
    }
    return out;
  };
}

PredictRows core_predictor(const std::vector<std::uint8_t>& blob) {
  return [&blob](const std::vector<std::vector<float>>& rows) { return run_core_network(blob, Role::ve, rows); };
}

struct MemberFit {
  double best_score = std::numeric_limits<double>::infinity();
  int best_step = 0;
  double last_loss = 0;
};

// `opt.steps` Adam steps of one member with the step size annealed from the
// VE's rate to opt.lr_min; every opt.check_every steps its validation k-step
// score is measured and the best parameters so far kept, then restored.
MemberFit fit_member(VirtualEnv& ve, const ReplayBuffer& train, const ObsNormaliser& norm,
                     const std::vector<LoggedStep>& steps, const VeFitOptions& opt, std::mt19937_64& rng) {
  const double lr0 = ve.params().lr;
  Batch batch;
  batch.resize(opt.batch, train.dim());
  std::vector<float> best(ve.net().params(), ve.net().params() + ve.net().param_count());
  MemberFit fit;
  const PredictRows predict = host_predictor(ve);
  for (int i = 1; i <= opt.steps; ++i) {
    const double progress = static_cast<double>(i - 1) / opt.steps;
    ve.set_lr(static_cast<float>(opt.lr_min + (lr0 - opt.lr_min) * 0.5 * (1 + std::cos(kPi * progress))));
    batch.simulated = 0;
    batch.validation = 0;
    sample_training_into(train, norm, rng, 0, opt.batch, batch);
    fit.last_loss = ve.train_step(batch);
    if (i % opt.check_every != 0 && i != opt.steps) continue;
    const double score = k_step_score(predict, steps, Split::validation, opt.select_horizon, ve.params().delta_scale);
    if (score < fit.best_score) {
      fit.best_score = score;
      fit.best_step = i;
      std::copy(ve.net().params(), ve.net().params() + ve.net().param_count(), best.begin());
    }
  }
  std::copy(best.begin(), best.end(), ve.net().params());
  return fit;
}

void print_errors(const char* title, const std::vector<std::uint8_t>& bytes, const std::vector<LoggedStep>& steps,
                  const ReplayBuffer& calibration, const PlantShapes& plant, const std::vector<float>* bound,
                  const VeFitOptions& opt) {
  const int dim = static_cast<int>(plant.state_names.size());
  InputRows rows(calibration.size());
  for (std::size_t i = 0; i < calibration.size(); ++i) {
    rows[i].assign(calibration.obs(i), calibration.obs(i) + dim);
    rows[i].push_back(calibration.action(i));
  }
  const InputRows predicted = run_core_network(bytes, Role::ve, rows);
  std::vector<std::vector<double>> k_rms;
  std::vector<std::size_t> windows(opt.horizons.size());
  for (std::size_t h = 0; h < opt.horizons.size(); ++h)
    k_rms.push_back(k_step_rms(core_predictor(bytes), steps, Split::calibration, opt.horizons[h], windows[h]));
  std::printf("%s:\n%-12s %14s %14s %14s", title, "channel", "one-step RMS", "no-change RMS", "bound (p99.9)");
  for (int k : opt.horizons) std::printf(" %14s", ("k=" + std::to_string(k) + " RMS").c_str());
  std::printf("\n");
  for (int k = 0; k < dim; ++k) {
    std::vector<double> e, still;
    for (std::size_t i = 0; i < calibration.size(); ++i) {
      e.push_back(predicted[i][static_cast<std::size_t>(k)] - calibration.next_obs(i)[k]);
      still.push_back(static_cast<double>(calibration.obs(i)[k]) - calibration.next_obs(i)[k]);
    }
    const std::string b = bound ? std::to_string((*bound)[static_cast<std::size_t>(k)]) : "-";
    std::printf("%-12s %14.6g %14.6g %14s", plant.state_names[static_cast<std::size_t>(k)].c_str(), rms(e), rms(still),
                b.c_str());
    for (const auto& r : k_rms) std::printf(" %14.6g", r[static_cast<std::size_t>(k)]);
    std::printf("\n");
  }
  std::printf("k-step windows (contiguous calibration rows):");
  for (std::size_t h = 0; h < opt.horizons.size(); ++h) std::printf(" k=%d: %zu", opt.horizons[h], windows[h]);
  std::printf("\n");
}

}  // namespace

int run_ve_fit(const VeFitOptions& opt) {
  if (opt.members < 1 || opt.steps < 1 || opt.batch < 1 || opt.block_rows < 1 || opt.check_every < 1 ||
      opt.select_horizon < 1 || opt.horizons.empty() || !(opt.heldout_share > 0 && opt.heldout_share < 1) ||
      !(opt.lr_min > 0))
    throw cli::UsageError("--members, --steps, --batch, --block-rows, --check-every, --select-horizon must be >= 1, "
                          "--heldout in (0, 1), --lr-min > 0");
  check_requested_plant(opt.plant);
  HostBlob blob = decode_named_blob(read_file(opt.base), opt.base);
  blob_plant(blob, opt.base, opt.plant);
  if (blob.number_type != NumberType::float32) throw std::runtime_error(opt.base + ": not a float32 blob");
  std::vector<std::uint8_t> compare_bytes;
  if (!opt.compare.empty()) {
    compare_bytes = read_file(opt.compare);
    const HostBlob other = decode_named_blob(compare_bytes, opt.compare);
    if (other.find(Role::ve) == nullptr) throw std::runtime_error(opt.compare + ": no VE to compare with");
    if (other.plant_id != blob.plant_id)
      throw std::runtime_error(opt.compare + ": a blob for plant '" + other.plant_id + "', the base's is '" +
                               blob.plant_id + "'");
  }
  const PlantShapes plant = plant_shapes_named(blob.plant_id);
  const int dim = static_cast<int>(plant.state_names.size());
  const PlantFacts facts = plant_facts(TrainConfig(blob.plant_id));
  const std::string log_text = read_input_file(opt.log, input_kind::kCsv);
  const std::vector<LoggedStep> steps = read_transition_log(opt.log, log_text, plant, opt);
  ReplayBuffer train(steps.size(), dim), validation(steps.size(), dim), calibration(steps.size(), dim);
  std::size_t runs = 0;
  for (const LoggedStep& s : steps) {
    (s.split == Split::train ? train : s.split == Split::validation ? validation : calibration).add(transition_of(s));
    runs += s.continues ? 0 : 1;
  }
  if (train.size() < static_cast<std::size_t>(opt.batch) || validation.size() == 0 || calibration.size() == 0)
    throw std::runtime_error(opt.log + ": " + std::to_string(train.size()) + " training, " +
                             std::to_string(validation.size()) + " validation and " +
                             std::to_string(calibration.size()) +
                             " calibration rows: too few to fit, validate and calibrate a VE");
  ObsNormaliser norm(dim);
  VeParams params;
  measure_normalisation(steps, plant, norm, params);

  std::mt19937_64 init_rng(opt.seed);
  std::vector<std::mt19937_64> member_init, member_batch;
  for (int m = 1; m < opt.members; ++m) member_init.emplace_back(opt.seed * 1000 + 100 + static_cast<std::uint64_t>(m));
  member_batch.resize(member_init.size());
  VeEnsemble ensemble(params, norm, init_rng, std::move(member_init), std::move(member_batch));
  std::vector<MemberFit> fits;
  int chosen = 0;
  for (int m = 0; m < ensemble.size(); ++m) {
    std::mt19937_64 batch_rng(opt.seed * 1000 + 200 + static_cast<std::uint64_t>(m));
    fits.push_back(fit_member(ensemble.member(m), train, norm, steps, opt, batch_rng));
    if (fits.back().best_score < fits[static_cast<std::size_t>(chosen)].best_score) chosen = m;
  }
  Batch held;
  recent_into(calibration, norm, static_cast<int>(calibration.size()), held);
  const VeCalibration cal = ensemble.calibrate(held);

  // The blob: the base's networks with the chosen member as its VE, and its bound.
  std::vector<HostNetwork> networks;
  for (HostNetwork& n : blob.networks) {
    if (n.role == Role::ve) continue;
    networks.push_back(std::move(n));
    if (networks.back().role == Role::actor)
      networks.push_back(ve_host_network(ensemble.member(chosen).net(), norm, params, facts));
  }
  blob.networks = std::move(networks);
  const std::string log_hash =
      sha256_hex({reinterpret_cast<const std::uint8_t*>(log_text.data()), log_text.size()}).substr(0, 16);
  const std::string suffix = " +ve fit log=" + log_hash;
  const std::size_t room = imbrt::blob::metadata::kProvenanceSize - suffix.size();
  if (blob.provenance.size() > room) {  // cut the base's text at a word, not inside one
    const std::size_t space = blob.provenance.rfind(' ', room);
    blob.provenance.resize(space == std::string::npos ? room : space);
  }
  blob.provenance += suffix;
  blob.ve_bound.clear();
  std::vector<std::uint8_t> bytes = encode_blob(blob);
  blob.ve_bound = measure_ve_bound(bytes, calibration);
  bytes = encode_blob(blob);

  std::printf("log %s: %zu transitions in %zu runs (%zu gaps or restarts); %zu training, %zu validation, %zu "
              "calibration\n",
              opt.log.c_str(), steps.size(), runs, runs - 1, train.size(), validation.size(), calibration.size());
  std::printf("ensemble: %d members, %d Adam steps each (step size %g -> %g, cosine), disagreement factor (q %.2f) %.3g\n",
              opt.members, opt.steps, static_cast<double>(params.lr), opt.lr_min, cal.quantile, cal.factor_all);
  for (std::size_t m = 0; m < fits.size(); ++m)
    std::printf("member %zu: last loss %.4g, validation k=%d score %.4g at step %d%s\n", m, fits[m].last_loss,
                opt.select_horizon, fits[m].best_score, fits[m].best_step,
                static_cast<int>(m) == chosen ? " (the blob's VE)" : "");
  print_errors("held-out (calibration) error of the fitted VE through core, physical units", bytes, steps,
               calibration, plant, &blob.ve_bound, opt);
  if (!compare_bytes.empty())
    print_errors((opt.compare + "'s VE on the same rows").c_str(), compare_bytes, steps, calibration, plant, nullptr,
                 opt);
  write_file(opt.out, bytes);
  std::printf("wrote %s: %s with the fitted VE and its bound; provenance: %s\n", opt.out.c_str(), opt.base.c_str(),
              blob.provenance.c_str());
  return 0;
}

}  // namespace imb::train
