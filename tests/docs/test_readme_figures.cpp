// The README's headline figures are the committed results. The mapping from a
// figure to its source is in the README itself, so regenerated figures stay
// checked:
//  - a table with a `scenario` column: each row's scenario (`name` from
//    bench/results/campaign/campaign.csv, `fixed16/name` from
//    campaign/fixed16/campaign.csv) and each strategy column (header starts
//    with the strategy: "VE bridging", "hold-last", "zero-action",
//    "no-detection") give one survival percentage;
//  - a table whose header names `sweep.csv`: numeric columns are blackout
//    lengths, rows are sweep variants, cells survival percentages;
//  - the training tables (first header cell "variant", or "variant
//    (`training/DIR/report.csv`)" for another report): rows are variants of
//    bench/results/training/report.csv (or the named one; a row's first cell
//    "NAME, ... (`training/DIR/report.csv`)" names its own), columns say which
//    statistic;
//  - the embedded-cost table (first header cell names `embedded-cost.csv`):
//    each row names its metric in backticks, each image column its CPU
//    ("Cortex-M4F", "Cortex-M3") and number type ("float", "Fixed16") in
//    bench/results/embedded-cost.csv; other columns (the anchors) are text;
//  - the headline benchmark table (first header cell names
//    `bench/results/headline/`, written by scripts/bench.sh): each row names
//    its file and metric ("`FILE`: `METRIC`"); value, unit, preset, commit and
//    CPU are that CSV row's, and every file there is quoted;
//  - the prose figures matched by the regexes below, recomputed here.
#include "tests/docs/markdown_tables.hpp"

namespace {

using namespace imb::doc_test;

std::string strategy_of(const std::string& header) {
  for (const auto& [prefix, strategy] : std::map<std::string, std::string>{
           {"VE bridging", "ve-bridging"}, {"hold-last", "hold-last"}, {"zero-action", "zero-action"},
           {"no-detection", "no-detection"}, {"VE only", "bridge-only"}}) {
    if (header.rfind(prefix, 0) == 0) return strategy;
  }
  return "";
}

class ReadmeFigures : public ::testing::Test {
 protected:
  const std::string readme = slurp(kRoot + "/README.md");
  const std::vector<Table> tables = tables_of(readme);
  const std::string results = kRoot + "/bench/results";
};

TEST_F(ReadmeFigures, CampaignSurvivalIsTheCommittedCampaignCsv) {
  const std::vector<CsvRow> float_csv = read_csv(results + "/campaign/campaign.csv");
  const std::vector<CsvRow> fixed_csv = read_csv(results + "/campaign/fixed16/campaign.csv");
  ASSERT_FALSE(float_csv.empty());
  ASSERT_FALSE(fixed_csv.empty());
  int checked = 0;
  for (const Table& t : tables) {
    std::size_t scenario_col = t.header.size();
    for (std::size_t i = 0; i < t.header.size(); ++i)
      if (t.header[i] == "scenario") scenario_col = i;
    if (scenario_col == t.header.size()) continue;
    for (const auto& row : t.rows) {
      std::string scenario = unquote(row.at(scenario_col));
      const bool fixed = scenario.rfind("fixed16/", 0) == 0;
      if (fixed) scenario = scenario.substr(8);
      ASSERT_FALSE(scenario.empty()) << "a campaign row without a `scenario`: " << row.front();
      for (std::size_t i = 0; i < t.header.size() && i < row.size(); ++i) {
        const std::string strategy = strategy_of(t.header[i]);
        if (strategy.empty()) continue;
        const CsvRow* r = find_row(fixed ? fixed_csv : float_csv, {{"scenario", scenario}, {"strategy", strategy}});
        ASSERT_NE(r, nullptr) << scenario << "/" << strategy << " is not in the campaign CSV";
        const auto figure = number_in(row[i]);
        ASSERT_TRUE(figure) << row[i];
        EXPECT_TRUE(agrees(*figure, 100.0 * std::stod(r->at("survival"))))
            << "README: " << scenario << (fixed ? " (fixed16)" : "") << ", " << strategy << " = " << row[i]
            << ", campaign.csv: " << r->at("survival");
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 3) << "no campaign table with a `scenario` column found in the README";
}

TEST_F(ReadmeFigures, NoNonFiniteCommandClaimIsTheCsvs) {
  ASSERT_NE(readme.find("No NaN or Inf ever reached the actuator"), std::string::npos);
  for (const std::string csv : {"/campaign/campaign.csv", "/campaign/fixed16/campaign.csv"})
    for (const CsvRow& r : read_csv(results + csv))
      EXPECT_EQ(r.at("nonfinite_commands"), "0") << csv << ": " << r.at("scenario") << "/" << r.at("strategy");
}

TEST_F(ReadmeFigures, BlackoutSweepIsTheCommittedSweepCsv) {
  const std::vector<CsvRow> sweep = read_csv(results + "/campaign/sweep.csv");
  ASSERT_FALSE(sweep.empty());
  int checked = 0;
  for (const Table& t : tables) {
    if (t.header.empty() || t.header.front().find("sweep.csv") == std::string::npos) continue;
    for (const auto& row : t.rows) {
      const std::string variant = strategy_of(row.front());
      ASSERT_FALSE(variant.empty()) << "unknown sweep variant: " << row.front();
      for (std::size_t i = 1; i < t.header.size() && i < row.size(); ++i) {
        const auto steps = number_in(t.header[i]);
        ASSERT_TRUE(steps) << t.header[i];
        const CsvRow* r =
            find_row(sweep, {{"blackout_steps", std::to_string(static_cast<int>(steps->value))}, {"variant", variant}});
        ASSERT_NE(r, nullptr) << variant << " at " << t.header[i] << " steps is not in sweep.csv";
        const auto figure = number_in(row[i]);
        ASSERT_TRUE(figure) << row[i];
        EXPECT_TRUE(agrees(*figure, 100.0 * std::stod(r->at("survival"))))
            << "README: " << variant << " at " << t.header[i] << " steps = " << row[i] << ", sweep.csv: "
            << r->at("survival");
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 2) << "no table naming sweep.csv found in the README";

  // "Longest single blackout the VE bridges with ≥ 95 % survival: **70 steps (1.4 s)**": the
  // bridge-only variant, every shorter swept length at ≥ 95 % too (campaign.md's definition).
  std::smatch m;
  const std::regex longest("Longest single blackout the VE bridges[^:]*: \\**([0-9]+) steps \\(([0-9.]+) s\\)");
  ASSERT_TRUE(std::regex_search(readme, m, longest)) << "the longest-blackout sentence moved";
  std::map<int, double> survival_by_length;
  for (const CsvRow& r : sweep)
    if (r.at("variant") == "bridge-only") survival_by_length[std::stoi(r.at("blackout_steps"))] = std::stod(r.at("survival"));
  int bridged = 0;
  for (const auto& [length, survival] : survival_by_length) {
    if (survival < 0.95) break;
    bridged = length;
  }
  EXPECT_EQ(std::stoi(m[1]), bridged);
  EXPECT_TRUE(agrees(*number_in(m[2]), bridged * 0.02)) << "20 ms control period";
}

// Which report.csv column a training-table header cell shows.
struct TrainingColumn {
  std::string value, seeds;  // report.csv columns; seeds: "k/n" counts ("k" of the `seeds` column)
  bool mean_std = false;
  std::string seeds_of = "seeds";  // the column k is out of
};
// "median real episodes to 1900" (reaching seeds, with their "k/n"); "... to
// 1900, all seeds" (non-reaching seeds counted as not reached: "> N" when the
// median seed did not reach it, an empty cell in report.csv).
std::optional<TrainingColumn> training_column(const std::string& header) {
  std::smatch m;
  const bool all = header.find("all seeds") != std::string::npos;
  if (header.find("mean ± std") != std::string::npos) return TrainingColumn{"final_avg40_mean", "", true};
  if (std::regex_search(header, m, std::regex("median real episodes to ([0-9]+)")))
    return all ? TrainingColumn{"reach" + m[1].str() + "_median_episodes_all", ""}
               : TrainingColumn{"reach" + m[1].str() + "_median_episodes", "reach" + m[1].str() + "_seeds"};
  if (std::regex_search(header, m, std::regex("median real steps to ([0-9]+)")))
    return TrainingColumn{"reach" + m[1].str() + "_median_real_steps" + (all ? "_all" : ""), ""};
  if (std::regex_search(header, m, std::regex("seeds reaching ([0-9]+)")))
    return TrainingColumn{"", "reach" + m[1].str() + "_seeds"};
  if (header.find("301–500, worst seed") != std::string::npos) return TrainingColumn{"avg40_301_500_min", ""};
  if (header.find("301–500") != std::string::npos) return TrainingColumn{"avg40_301_500_mean", ""};
  if (header.find("test: largest pole angle") != std::string::npos) return TrainingColumn{"eval_worst_abs_theta", ""};
  if (header.find("test: RMS pole angle") != std::string::npos) return TrainingColumn{"eval_rms_theta_mean", ""};
  if (header.find("test: seeds all balanced") != std::string::npos)
    return TrainingColumn{"", "eval_all_balanced_seeds", false, "eval_seeds"};
  return std::nullopt;
}

void expect_cell(const std::string& cell, const CsvRow& r, const TrainingColumn& c) {
  std::smatch m;
  if (c.mean_std) {
    ASSERT_TRUE(std::regex_search(cell, m, std::regex("([0-9.,]+) ± ([0-9.,]+)"))) << cell;
    EXPECT_TRUE(agrees(*number_in(m[1]), std::stod(r.at("final_avg40_mean")))) << cell;
    EXPECT_TRUE(agrees(*number_in(m[2]), std::stod(r.at("final_avg40_std")))) << cell;
    return;
  }
  if (!c.value.empty()) {
    if (r.at(c.value).empty()) {
      EXPECT_NE(cell.find("> "), std::string::npos) << cell << ": " << c.value << " is not reached in report.csv";
    } else {
      ASSERT_EQ(cell.find("> "), std::string::npos) << cell << " vs " << c.value << " " << r.at(c.value);
      EXPECT_TRUE(agrees(*number_in(cell), std::stod(r.at(c.value)))) << cell << " vs " << c.value << " " << r.at(c.value);
    }
  }
  if (!c.seeds.empty()) {
    ASSERT_TRUE(std::regex_search(cell, m, std::regex("([0-9]+)/([0-9]+)"))) << cell;
    EXPECT_EQ(m[1].str() + "/" + m[2].str(), r.at(c.seeds) + "/" + r.at(c.seeds_of)) << cell;
  }
}

// The report.csv a training table shows, from its first header cell:
// "variant" is training/report.csv; "variant (`training/DIR/report.csv`)"
// names another report (a protocol run with an option set, for example).
std::optional<std::string> training_report_of(const std::string& first_header_cell) {
  if (first_header_cell == "variant") return "training/report.csv";
  static const std::regex named(R"(^variant \(`(training/[a-z0-9_-]+/report\.csv)`\)$)");
  std::smatch m;
  if (std::regex_match(first_header_cell, m, named)) return m[1].str();
  return std::nullopt;
}

// A row's variant and report: "NAME" from the table's report, or "NAME,
// what was set (`training/DIR/report.csv`)" from the report it names.
std::pair<std::string, std::string> training_row_of(const std::string& first_cell, const std::string& table_report) {
  static const std::regex named(R"(^([a-z0-9-]+)\b.*\(`(training/[a-z0-9_-]+/report\.csv)`\)$)");
  std::smatch m;
  if (std::regex_match(first_cell, m, named)) return {m[1].str(), m[2].str()};
  return {first_cell, table_report};
}

TEST_F(ReadmeFigures, TrainingTableIsTheCommittedReportCsv) {
  int checked = 0;
  for (const Table& t : tables) {
    const auto source = t.header.empty() ? std::nullopt : training_report_of(t.header.front());
    if (!source) continue;
    for (const auto& row : t.rows) {
      const auto [variant, row_source] = training_row_of(row.front(), *source);
      const std::vector<CsvRow> report = read_csv(results + "/" + row_source);
      ASSERT_FALSE(report.empty()) << row_source << " is missing or empty";
      const CsvRow* r = find_row(report, {{"variant", variant}});
      ASSERT_NE(r, nullptr) << variant << " is not in " << row_source;
      for (std::size_t i = 1; i < t.header.size() && i < row.size(); ++i) {
        const auto column = training_column(t.header[i]);
        ASSERT_TRUE(column) << "a training column the test cannot map: " << t.header[i];
        expect_cell(row[i], *r, *column);
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 4) << "no training table (first header cell \"variant\") found in the README";
}

// Sentences such as "`imb-gated` ... a median of 92 real episodes to 1900"
// (the all-seeds median) and "`ddpg` ... ends at a mean last-40 average of
// 1084 over 301–500".
TEST_F(ReadmeFigures, TrainingProseIsTheCommittedReportCsv) {
  const std::vector<CsvRow> report = read_csv(results + "/training/report.csv");
  int checked = 0;
  const std::regex median("`([a-z0-9-]+)`[^.`]*?a median of\\s+([0-9]+)\\s+real episodes to ([0-9]+)");
  for (std::sregex_iterator it(readme.begin(), readme.end(), median), end; it != end; ++it) {
    const CsvRow* r = find_row(report, {{"variant", (*it)[1]}});
    ASSERT_NE(r, nullptr) << (*it)[0];
    const std::string column = "reach" + (*it)[3].str() + "_median_episodes_all";
    ASSERT_FALSE(r->at(column).empty()) << (*it)[0] << ": not reached in report.csv";
    EXPECT_TRUE(agrees(*number_in((*it)[2]), std::stod(r->at(column)))) << (*it)[0] << " vs " << r->at(column);
    ++checked;
  }
  const std::regex late("`([a-z0-9-]+)`[^.`]*?a mean last-40 average of\\s+([0-9,]+)\\s+over 301–500");
  for (std::sregex_iterator it(readme.begin(), readme.end(), late), end; it != end; ++it) {
    const CsvRow* r = find_row(report, {{"variant", (*it)[1]}});
    ASSERT_NE(r, nullptr) << (*it)[0];
    EXPECT_TRUE(agrees(*number_in((*it)[2]), std::stod(r->at("avg40_301_500_mean")))) << (*it)[0];
    ++checked;
  }
  EXPECT_GE(checked, 2) << "no training sentence the test can check found in the README";
}

// "The whole protocol (84 runs) ... (`training/DIR/per_seed.csv`): 3.64 h of CPU, 1.82 h
// on 2 cores; the sweep took 1 h 54 min of wall time": the sum of cpu_s over the runs
// of that per_seed.csv, half of it, and the sum of the final "elapsed" of DIR's sweep-*.log.
TEST_F(ReadmeFigures, ProtocolCpuTimeIsThePerSeedCsv) {
  std::smatch m;
  const std::regex claim(R"(whole protocol \(([0-9]+) runs\)[^(]*\(`(training/[a-z0-9_-]+)/per_seed\.csv`\)[^0-9]*([0-9.]+) h of CPU, ([0-9.]+) h on 2 cores)");
  ASSERT_TRUE(std::regex_search(readme, m, claim)) << "the protocol CPU-time sentence moved";
  const std::vector<CsvRow> runs = read_csv(results + "/" + m[2].str() + "/per_seed.csv");
  double cpu = 0;
  int counted = 0;
  for (const CsvRow& r : runs) {
    ASSERT_FALSE(r.at("cpu_s").empty()) << r.at("variant") << " seed " << r.at("seed") << " has no cpu_s";
    cpu += std::stod(r.at("cpu_s"));
    ++counted;
  }
  EXPECT_EQ(counted, std::stoi(m[1])) << m[0];
  EXPECT_TRUE(agrees(*number_in(m[3]), cpu / 3600)) << m[0] << " vs " << cpu / 3600;
  EXPECT_TRUE(agrees(*number_in(m[4]), cpu / 7200)) << m[0] << " vs " << cpu / 7200;

  std::smatch w;
  ASSERT_TRUE(std::regex_search(readme, w, std::regex(R"(the sweep took ([0-9]+) h ([0-9]+) min of wall time)")))
      << "the protocol wall-time clause moved";
  long seconds = 0;
  int logs = 0;
  const std::regex elapsed(R"(elapsed (?:([0-9]+)h)?([0-9]+)m([0-9]+)s)");
  for (const auto& e : std::filesystem::directory_iterator(results + "/" + m[2].str())) {
    const std::string name = e.path().filename().string();
    if (name.rfind("sweep-", 0) != 0 || e.path().extension() != ".log") continue;
    const std::string log = slurp(e.path().string());
    std::smatch last;
    for (std::sregex_iterator it(log.begin(), log.end(), elapsed), end; it != end; ++it) last = *it;
    ASSERT_FALSE(last.empty()) << name << " has no elapsed time";
    seconds += (last[1].matched ? std::stol(last[1]) * 3600 : 0) + std::stol(last[2]) * 60 + std::stol(last[3]);
    ++logs;
  }
  ASSERT_GT(logs, 0) << "no sweep-*.log beside " << m[2].str() << "/per_seed.csv";
  EXPECT_EQ(std::stol(w[1]) * 60 + std::stol(w[2]), (seconds + 30) / 60) << w[0] << " vs " << seconds << " s in the logs";
}

// (cpu, number_type) of embedded-cost.csv that a column header names, if any.
std::optional<std::pair<std::string, std::string>> image_of(const std::string& header) {
  const std::string cpu = header.find("Cortex-M4") != std::string::npos   ? "cortex-m4"
                          : header.find("Cortex-M3") != std::string::npos ? "cortex-m3"
                                                                           : "";
  const std::string type = header.find("Fixed16") != std::string::npos ? "fixed"
                           : header.find("float") != std::string::npos  ? "float"
                                                                        : "";
  if (cpu.empty() || type.empty()) return std::nullopt;
  return std::make_pair(cpu, type);
}

TEST_F(ReadmeFigures, EmbeddedCostTableIsTheCommittedCostCsv) {
  const std::vector<CsvRow> cost = read_csv(results + "/embedded-cost.csv");
  ASSERT_FALSE(cost.empty());
  int checked = 0;
  for (const Table& t : tables) {
    if (t.header.empty() || t.header.front().find("embedded-cost.csv") == std::string::npos) continue;
    for (const auto& row : t.rows) {
      const std::string metric = unquote(row.front());
      ASSERT_FALSE(metric.empty()) << "an embedded-cost row without a `metric`: " << row.front();
      for (std::size_t i = 1; i < t.header.size() && i < row.size(); ++i) {
        const auto image = image_of(t.header[i]);
        if (!image) continue;
        const CsvRow* r =
            find_row(cost, {{"cpu", image->first}, {"number_type", image->second}, {"metric", metric}});
        ASSERT_NE(r, nullptr) << metric << " for " << t.header[i] << " is not in embedded-cost.csv";
        const auto figure = number_in(row[i]);
        ASSERT_TRUE(figure) << row[i];
        EXPECT_TRUE(agrees(*figure, std::stod(r->at("value"))))
            << "README: " << metric << ", " << t.header[i] << " = " << row[i] << ", embedded-cost.csv: " << r->at("value");
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 20) << "no embedded-cost table (first header cell names embedded-cost.csv) found in the README";
}

TEST_F(ReadmeFigures, TrainedActorQuantisationErrorIsQuantizeTxt) {
  // "(X % worst on the trained actor ..., `campaign/fixed16/quantize.txt`": the actor's
  // "worst X% of range" line of that file.
  std::smatch quoted;
  ASSERT_TRUE(std::regex_search(readme, quoted, std::regex("\\(([0-9.]+) % worst on the trained actor[^`]*`campaign/fixed16/quantize\\.txt`")))
      << "the README quotes no quantisation error of the trained actor";
  const std::string report = slurp(results + "/campaign/fixed16/quantize.txt");
  std::smatch measured;
  ASSERT_TRUE(std::regex_search(report, measured, std::regex("\nactor:[^\n]*\n[^\n]*worst ([0-9.]+)% of range")))
      << "quantize.txt has no actor error line";
  EXPECT_EQ(quoted[1].str(), measured[1].str());
}

// The longest swept blackout bridged with >= 95 % survival, every shorter one too (campaign.md's rule).
int longest_bridged(const std::vector<CsvRow>& rows, const std::string& blob) {
  std::map<int, double> survival;
  for (const CsvRow& r : rows)
    if (r.at("blob") == blob) survival[std::stoi(r.at("blackout_steps"))] = std::stod(r.at("bridge_only_survival_percent"));
  int longest = 0;
  for (const auto& [steps, percent] : survival) {
    if (percent < 95.0) break;
    longest = steps;
  }
  return longest;
}

TEST_F(ReadmeFigures, VeSwapIsTheCommittedVeSwapCsv) {
  const std::vector<CsvRow> rows = read_csv(results + "/campaign/ve-swap/ve-swap.csv");
  ASSERT_FALSE(rows.empty());
  std::smatch m;
  ASSERT_TRUE(std::regex_search(readme, m, std::regex("the new\\s+actor with the previous blob's VE \\(`imb blob replace`\\) bridges "
                                                      "([0-9]+) steps again, the previous actor\\s+with the new VE ([0-9]+)")))
      << "the README does not quote the VE swap";
  EXPECT_EQ(std::stoi(m[1]), longest_bridged(rows, "new-actor-old-ve"));
  EXPECT_EQ(std::stoi(m[2]), longest_bridged(rows, "old-actor-new-ve"));
}

TEST_F(ReadmeFigures, HeadlineBenchmarkTableIsTheCommittedHeadlineCsvs) {
  const std::string dir = results + "/headline";
  std::set<std::string> files, quoted;
  ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir << " is missing (scripts/bench.sh writes it)";
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".csv") files.insert(e.path().filename().string());
  ASSERT_FALSE(files.empty()) << dir << ": no CSV (scripts/bench.sh writes them)";
  static const std::regex source("`([^`]+\\.csv)`: `([^`]+)`");
  int checked = 0;
  for (const Table& t : tables) {
    if (t.header.empty() || t.header.front().find("`bench/results/headline/`") == std::string::npos) continue;
    ASSERT_EQ(t.header.size(), 7u) << "headline table: description, value, unit, source, preset, commit, CPU";
    for (const auto& row : t.rows) {
      ASSERT_EQ(row.size(), t.header.size()) << row.front();
      std::smatch m;
      ASSERT_TRUE(std::regex_search(row[3], m, source)) << "no `FILE`: `METRIC` in " << row[3];
      const std::string file = m[1], metric = m[2];
      ASSERT_TRUE(files.count(file)) << file << " is not in bench/results/headline/";
      const std::vector<CsvRow> csv = read_csv(dir + "/" + file);
      const CsvRow* r = find_row(csv, {{"metric", metric}});
      ASSERT_NE(r, nullptr) << metric << " is not in " << file;
      const auto figure = number_in(row[1]);
      ASSERT_TRUE(figure) << row[1];
      EXPECT_TRUE(agrees(*figure, std::stod(r->at("value"))))
          << "README: " << row.front() << " = " << row[1] << ", " << file << ": " << r->at("value");
      EXPECT_EQ(row[2], r->at("unit")) << metric;
      EXPECT_EQ(row[4], r->at("preset")) << metric;
      EXPECT_EQ(row[5], r->at("commit")) << metric;
      EXPECT_EQ(row[6], r->at("cpu")) << metric;
      quoted.insert(file);
      ++checked;
    }
  }
  EXPECT_GE(checked, 1) << "no headline table (first header cell names `bench/results/headline/`) in the README";
  for (const std::string& f : files) EXPECT_TRUE(quoted.count(f)) << f << " is not quoted in the README's headline table";
}

}  // namespace
