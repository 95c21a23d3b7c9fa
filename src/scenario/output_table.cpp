// The [output] table: the CSV file and the decimation of its rows (docs/scenarios.md).

#include <limits>
#include <string>
#include <vector>

#include "table.hpp"

namespace ccr::io::scenario_parser {

namespace {

const std::vector<std::string> kOutputKeys = {"file", "decimation"};

void read_output(Parser& p, Scenario& sc) {
  const toml::table* output = p.table("output");
  if (output) p.check_keys(*output, "output", kOutputKeys);
  sc.output_file = sc.name + ".csv";
  if (const toml::node* f = p.node_at(output, "file")) {
    sc.output_file = p.string("output.file", *f);
    if (sc.output_file.empty()) p.fail("output.file", f, "must not be empty (a CSV path, or \"-\" for stdout)");
  }
  if (const toml::node* d = p.node_at(output, "decimation")) {
    const long long dec = p.integer("output.decimation", *d);
    if (dec < 1 || dec > std::numeric_limits<int>::max())
      p.fail("output.decimation", d, "must be an integer in 1.." + std::to_string(std::numeric_limits<int>::max()) +
                                       " (got " + repr(*d) + ")");
    sc.decimation = static_cast<int>(dec);
  }
}

void write_output(detail::JsonWriter& w, const Scenario& sc, const Model<double, Dynamic>&) {
  w.key("file").value(sc.output_file);
  w.key("decimation").value(sc.decimation);
}

}  // namespace

extern const ScenarioTable output_table = {"output", nullptr, read_output, write_output};

}  // namespace ccr::io::scenario_parser
