// docs/trainer.md's protocol tables are the committed reports: every figure
// in them is recomputed here from bench/results/training/ (report.csv,
// per_seed.csv, head_to_head.csv of the protocol and of the option reports).
// The tables are found by their first header cell:
//  - "variant" then "s10", "s20", ...: real episode at which each seed first
//    reached a last-40 average of 1900 (per_seed.csv; "> 500" when it never
//    did), and the all-seeds median (report.csv);
//  - "component (with → without)": the ablation table, variants in the "with"
//    and "without" columns, each statistic written "with / without";
//  - "run": the options table, a row's first backticked name is its variant
//    and a backticked `training/DIR/report.csv` names the report it comes
//    from (training/report.csv otherwise);
//  - "variant" then "baseline": head_to_head.csv, seed by seed.
#include "tests/docs/markdown_tables.hpp"

namespace {

using namespace imb::doc_test;

const std::string kTraining = kRoot + "/bench/results/training";

class TrainerDocFigures : public ::testing::Test {
 protected:
  const std::vector<Table> tables = tables_of(slurp(kRoot + "/docs/trainer.md"));
  const std::vector<CsvRow> report = read_csv(kTraining + "/report.csv");
  const std::vector<CsvRow> per_seed = read_csv(kTraining + "/per_seed.csv");

  const Table* table_starting(const std::string& first, const std::string& second = "") const {
    for (const Table& t : tables)
      if (t.header.size() >= 2 && t.header[0].rfind(first, 0) == 0 &&
          (second.empty() || t.header[1].rfind(second, 0) == 0))
        return &t;
    return nullptr;
  }
};

const CsvRow& row_of(const std::vector<CsvRow>& csv, const std::string& variant, const std::string& source) {
  const CsvRow* r = find_row(csv, {{"variant", variant}});
  if (r == nullptr) throw std::runtime_error("'" + variant + "' is not in " + source);
  return *r;
}

// A cell "N" against a CSV value, or a "not reached" spelling against an empty one.
void expect_figure(const std::string& cell, const std::string& value, const std::string& what) {
  if (value.empty()) {
    EXPECT_TRUE(cell.find("> ") != std::string::npos || cell.find("not reached") != std::string::npos)
        << what << ": the document says " << cell << ", the CSV: not reached";
    return;
  }
  const auto figure = number_in(cell);
  ASSERT_TRUE(figure) << what << ": " << cell;
  EXPECT_TRUE(agrees(*figure, std::stod(value))) << what << ": the document says " << cell << ", the CSV " << value;
}

// "1997 (1991)": the mean over seeds and the worst seed of the 301–500 window.
void expect_mean_and_worst(const std::string& cell, const CsvRow& r, const std::string& what) {
  std::smatch m;
  ASSERT_TRUE(std::regex_search(cell, m, std::regex(R"(([0-9.,]+) \(([0-9.,]+)\))"))) << what << ": " << cell;
  EXPECT_TRUE(agrees(*number_in(m[1]), std::stod(r.at("avg40_301_500_mean")))) << what << ": " << cell;
  EXPECT_TRUE(agrees(*number_in(m[2]), std::stod(r.at("avg40_301_500_min")))) << what << ": " << cell;
}

std::vector<std::string> halves(const std::string& cell) {
  const auto slash = cell.find(" / ");
  if (slash == std::string::npos) return {cell};
  return {cell.substr(0, slash), cell.substr(slash + 3)};
}

// Seeds where `with` reached 1900 in fewer real steps than `without` on the same
// seed (a `without` that never reached it counts as more), over the common seeds.
std::pair<int, int> fewer_steps_to_1900(const std::vector<CsvRow>& per_seed, const std::string& with,
                                        const std::string& without) {
  int fewer = 0, common = 0;
  for (const CsvRow& a : per_seed) {
    if (a.at("variant") != with) continue;
    const CsvRow* b = find_row(per_seed, {{"variant", without}, {"seed", a.at("seed")}});
    if (b == nullptr) continue;
    ++common;
    const std::string& sa = a.at("reach1900_real_steps");
    const std::string& sb = b->at("reach1900_real_steps");
    if (!sa.empty() && (sb.empty() || std::stoll(sa) < std::stoll(sb))) ++fewer;
  }
  return {fewer, common};
}

TEST_F(TrainerDocFigures, PerSeedEpisodesTo1900AreThePerSeedCsv) {
  const Table* t = table_starting("variant", "s10");
  ASSERT_NE(t, nullptr) << "the per-seed table (variant | s10 | ...) moved";
  int checked = 0;
  for (const auto& row : t->rows) {
    const std::string variant = unquote(row.front());
    for (std::size_t i = 1; i < t->header.size() && i < row.size(); ++i) {
      const std::string& h = t->header[i];
      if (h == "median") {
        expect_figure(row[i], row_of(report, variant, "report.csv").at("reach1900_median_episodes_all"),
                      variant + " median");
      } else {
        ASSERT_EQ(h.front(), 's') << h;
        const CsvRow* r = find_row(per_seed, {{"variant", variant}, {"seed", h.substr(1)}});
        ASSERT_NE(r, nullptr) << variant << " seed " << h.substr(1) << " is not in per_seed.csv";
        expect_figure(row[i], r->at("reach1900_episode"), variant + " " + h);
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 7 * 10);
}

TEST_F(TrainerDocFigures, AblationTableIsTheCommittedReport) {
  const Table* t = table_starting("component (with");
  ASSERT_NE(t, nullptr) << "the ablation table moved";
  int checked = 0;
  for (const auto& row : t->rows) {
    ASSERT_EQ(row.size(), t->header.size()) << row.front();
    const std::vector<std::string> variants{unquote(row[1]), unquote(row[2])};
    for (std::size_t i = 3; i < row.size(); ++i) {
      const std::string& h = t->header[i];
      if (h.find("needed fewer real steps") != std::string::npos) {
        const auto [fewer, common] = fewer_steps_to_1900(per_seed, variants[0], variants[1]);
        EXPECT_EQ(row[i], std::to_string(fewer) + "/" + std::to_string(common)) << row.front();
        ++checked;
        continue;
      }
      const std::vector<std::string> cells = halves(row[i]);
      ASSERT_EQ(cells.size(), 2u) << h << ": " << row[i];
      for (int k = 0; k < 2; ++k) {
        const CsvRow& r = row_of(report, variants[k], "report.csv");
        const std::string what = row.front() + ", " + variants[k] + ", " + h;
        if (h.find("median episodes to 1900") != std::string::npos)
          expect_figure(cells[k], r.at("reach1900_median_episodes_all"), what);
        else if (h.find("median real steps to 1900") != std::string::npos)
          expect_figure(cells[k], r.at("reach1900_median_real_steps_all"), what);
        else if (h.find("avg40 301–500") != std::string::npos)
          expect_mean_and_worst(cells[k], r, what);
        else
          ADD_FAILURE() << "a column the test cannot map: " << h;
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 10 * 7);
}

// The first backticked name in a cell: "`imb-gated-early` + `td3.enabled` ..." -> imb-gated-early.
std::string first_quoted(const std::string& cell) {
  std::smatch m;
  return std::regex_search(cell, m, std::regex("`([^`]+)`")) ? m[1].str() : "";
}

// "(lo–hi)": the first and the last seed's real episode to 1900, over the seeds that reached it.
std::string reach1900_range(const std::vector<CsvRow>& per_seed, const std::string& variant) {
  std::vector<int> episodes;
  for (const CsvRow& s : per_seed)
    if (s.at("variant") == variant && !s.at("reach1900_episode").empty())
      episodes.push_back(std::stoi(s.at("reach1900_episode")));
  if (episodes.empty()) return "(none reached it)";
  const auto [lo, hi] = std::minmax_element(episodes.begin(), episodes.end());
  return "(" + std::to_string(*lo) + "–" + std::to_string(*hi) + ")";
}

// The report a row of the options table names, or the protocol's.
std::string report_dir_of(const std::string& cell) {
  std::smatch m;
  if (std::regex_search(cell, m, std::regex(R"(`training/([a-z0-9_-]+)/report\.csv`)"))) return "/" + m[1].str();
  return "";
}

TEST_F(TrainerDocFigures, OptionsTableIsTheOptionReports) {
  const Table* t = table_starting("run");
  ASSERT_NE(t, nullptr) << "the options table moved";
  int checked = 0;
  for (const auto& row : t->rows) {
    const std::string variant = first_quoted(row.front());
    const std::string dir = kTraining + report_dir_of(row.front());
    const std::vector<CsvRow> dir_report = read_csv(dir + "/report.csv");
    const CsvRow& r = row_of(dir_report, variant, dir + "/report.csv");
    const std::vector<CsvRow> seeds = read_csv(dir + "/per_seed.csv");
    const std::vector<CsvRow> h2h = read_csv(dir + "/head_to_head.csv");
    for (std::size_t i = 1; i < t->header.size() && i < row.size(); ++i) {
      const std::string& h = t->header[i];
      const std::string what = row.front() + ", " + h;
      std::smatch m;
      if (h.find("median episodes to 1900 (range)") != std::string::npos) {
        expect_figure(row[i], r.at("reach1900_median_episodes_all"), what);
        EXPECT_NE(row[i].find(reach1900_range(seeds, variant)), std::string::npos) << what;
      } else if (h.find("median real steps to 1900") != std::string::npos) {
        expect_figure(row[i], r.at("reach1900_median_real_steps_all"), what);
      } else if (h.find("avg40 301–500") != std::string::npos) {
        expect_mean_and_worst(row[i], r, what);
      } else if (h.find("worst |θ| over seeds, mean RMS θ") != std::string::npos) {
        ASSERT_TRUE(std::regex_search(row[i], m, std::regex(R"(([0-9.]+), ([0-9.]+))"))) << what << ": " << row[i];
        EXPECT_TRUE(agrees(*number_in(m[1]), std::stod(r.at("eval_worst_abs_theta")))) << what << ": " << row[i];
        EXPECT_TRUE(agrees(*number_in(m[2]), std::stod(r.at("eval_rms_theta_mean")))) << what << ": " << row[i];
      } else if (h.find("fewer real steps than `ddpg` / `ddpg-matched`, every level") != std::string::npos) {
        std::string expected;
        for (const char* baseline : {"ddpg", "ddpg-matched"}) {
          const CsvRow* b = find_row(h2h, {{"variant", variant}, {"baseline", baseline}});
          ASSERT_NE(b, nullptr) << variant << " against " << baseline << " is not in " << dir << "/head_to_head.csv";
          expected += (expected.empty() ? "" : ", ") + b->at("fewer_at_every_level") + "/" + b->at("seeds");
        }
        EXPECT_EQ(row[i], expected) << what;
      } else {
        ADD_FAILURE() << "a column the test cannot map: " << h;
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 5 * 5);
}

TEST_F(TrainerDocFigures, AgainstTheBaselinesIsTheHeadToHeadCsv) {
  const Table* t = table_starting("variant", "baseline");
  ASSERT_NE(t, nullptr) << "the seed-by-seed table moved";
  const std::vector<CsvRow> h2h = read_csv(kTraining + "/head_to_head.csv");
  int checked = 0;
  for (const auto& row : t->rows) {
    const CsvRow* r = find_row(h2h, {{"variant", row[0]}, {"baseline", row[1]}});
    ASSERT_NE(r, nullptr) << row[0] << " against " << row[1] << " is not in head_to_head.csv";
    for (std::size_t i = 2; i < t->header.size() && i < row.size(); ++i) {
      const std::string& h = t->header[i];
      const std::string column = h == "every level" ? "fewer_at_every_level" : "fewer_real_steps_to_" + h.substr(h.find_first_of("0123456789"));
      ASSERT_TRUE(r->count(column)) << "a column the test cannot map: " << h;
      EXPECT_EQ(row[i], r->at(column) + "/" + r->at("seeds")) << row[0] << " against " << row[1] << ", " << h;
      ++checked;
    }
  }
  EXPECT_GE(checked, 10 * 2 * 5);
}

}  // namespace
