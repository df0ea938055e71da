#include "tools/train/run_folder_format.hpp"

#include <limits>

#include <nlohmann/json.hpp>

namespace imb::train {

namespace {

template <typename Int>
nlohmann::ordered_json value_or_null(const std::optional<Int>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

template <typename Int>
std::optional<Int> optional_int(const nlohmann::json& j) {
  if (j.is_null()) return std::nullopt;
  return j.get<Int>();
}

}  // namespace

std::optional<std::string> missing_run_file(const std::filesystem::path& dir) {
  for (const char* name : kFinishedRunFiles) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(dir / name, ec)) return std::string(name);
  }
  return std::nullopt;
}

double number_or_nan(const nlohmann::json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}

void to_json(nlohmann::ordered_json& j, const ReachPoint& p) {
  j["episode"] = value_or_null(p.episode);
  j["real_steps"] = value_or_null(p.real_steps);
}

void from_json(const nlohmann::json& j, ReachPoint& p) {
  p.episode = optional_int<int>(j.at("episode"));
  p.real_steps = optional_int<std::int64_t>(j.at("real_steps"));
}

void to_json(nlohmann::ordered_json& j, const BlobEval& e) {
  j["episodes"] = e.episodes;
  j["balanced"] = e.balanced;
  j["mean_steps"] = e.mean_steps;
  j["worst_abs_theta"] = e.worst_abs_theta;
  j["rms_theta"] = e.rms_theta;
  j["worst_abs_x"] = e.worst_abs_x;
  j["passed"] = e.passed;
  j["mean_return"] = e.mean_return;
  j["ve_bound"] = e.ve_bound.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(e.ve_bound);
}

void from_json(const nlohmann::json& j, BlobEval& e) {
  e.episodes = j.at("episodes").get<int>();
  e.balanced = j.at("balanced").get<int>();
  if (j.contains("mean_steps")) e.mean_steps = number_or_nan(j.at("mean_steps"));
  e.worst_abs_theta = number_or_nan(j.at("worst_abs_theta"));
  e.rms_theta = number_or_nan(j.at("rms_theta"));
  e.worst_abs_x = number_or_nan(j.at("worst_abs_x"));
  if (j.contains("passed")) e.passed = j.at("passed").get<bool>();
  if (j.contains("mean_return")) e.mean_return = number_or_nan(j.at("mean_return"));
  e.ve_bound.clear();
  if (j.contains("ve_bound") && !j.at("ve_bound").is_null())
    for (const nlohmann::json& x : j.at("ve_bound")) e.ve_bound.push_back(static_cast<float>(number_or_nan(x)));
}

}  // namespace imb::train
