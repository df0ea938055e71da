#pragma once
// The scenario key table: one row per fault kind — its TOML table, its keys,
// its parser (scenario.cpp), its text in docs/scenarios.md and its bit in the
// fault mask (fault_flags.hpp), which is what its injector sets
// (sensor_injector.hpp, link_injector.hpp, host_ports.hpp). Parsing refuses
// any table or key not in it; the docs' key tables are rendered from it (a
// test compares them with docs/scenarios.md); the mask of faults a
// validating runtime can notice is the union of its sensor and link rows.
// Adding a fault = one row here + its injector.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace imb::fault {

class KeyReader;  // scenario.cpp: reads a table's keys, naming the file and key on error
struct Scenario;

struct ScenarioKey {
  std::string_view section;  // "sensor", "link" or "actuator": the top-level table
  std::string_view name;     // the fault's table under it: [section.name]
  bool windowed;             // takes the window keys first / length / every (docs/scenarios.md, "Windows")
  std::vector<std::string_view> keys;  // its own keys
  std::string_view keys_doc;           // the keys column of the docs' table
  std::string_view effect;             // the effect column
  std::uint32_t bit;                   // the FaultBit its injector sets (0: not a fault, e.g. latency)
  void (*parse)(const KeyReader&, Scenario&);
};

std::span<const ScenarioKey> scenario_keys();

// The docs' table of one section, rendered from the rows (header included).
std::string scenario_key_docs(std::string_view section);

// The union of the rows' bits of one section.
std::uint32_t fault_mask(std::string_view section);

}  // namespace imb::fault
