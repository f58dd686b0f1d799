// dgpos lambda: integer least squares of a float ambiguity vector (LAMBDA), JSON in/out.
#include <fstream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "dgpos/gnss/lambda.hpp"
#include "dgpos/io/atomic_file.hpp"
#include "dgpos/io/text.hpp"

namespace {
struct Opts {
  std::string in, out;
};
}  // namespace

DGPOS_COMMAND("lambda", "LAMBDA integer least squares: {float, Q, candidates} JSON -> candidates + squared norms",
              [](CLI::App& sub) {
  auto o = std::make_shared<Opts>();
  sub.add_option("--in", o->in, "Problem JSON: {\"float\":[...], \"Q\":[[...],...], \"candidates\":2}")->required();
  sub.add_option("--out", o->out, "Result JSON: {\"candidates\":[[...],...], \"sqnorm\":[...]}")->required();
  return dgpos::cli::Runner([o]() {
    using dgpos::DataError;
    auto text = dgpos::io::ReadWholeFile(o->in);
    if (!text) throw DataError(text.error());
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text.value());
    } catch (const nlohmann::json::parse_error& e) {
      throw DataError(o->in, 0, "", std::string("not valid JSON: ") + e.what());
    }
    if (!j.is_object() || !j.contains("float") || !j["float"].is_array()) throw DataError(o->in, 0, "float", "missing array");
    if (!j.contains("Q") || !j["Q"].is_array()) throw DataError(o->in, 0, "Q", "missing matrix");
    const int n = static_cast<int>(j["float"].size());
    int m = 2;
    if (j.contains("candidates")) {
      if (!j["candidates"].is_number_integer()) throw DataError(o->in, 0, "candidates", "must be an integer");
      m = j["candidates"].get<int>();
    }
    Eigen::VectorXd a(n);
    Eigen::MatrixXd Q(n, n);
    if (static_cast<int>(j["Q"].size()) != n) throw DataError(o->in, 0, "Q", "must have as many rows as 'float' has entries");
    for (int i = 0; i < n; ++i) {
      if (!j["float"][i].is_number()) throw DataError(o->in, 0, "float", "entry " + std::to_string(i) + " is not a number");
      a(i) = j["float"][i].get<double>();
      const auto& row = j["Q"][i];
      if (!row.is_array() || static_cast<int>(row.size()) != n) throw DataError(o->in, 0, "Q", "row " + std::to_string(i) + " must have " + std::to_string(n) + " numbers");
      for (int k = 0; k < n; ++k) {
        if (!row[k].is_number()) throw DataError(o->in, 0, "Q", "entry not a number");
        Q(i, k) = row[k].get<double>();
      }
    }
    auto r = dgpos::gnss::Lambda(a, Q, m);
    if (!r) {
      dgpos::Error e = r.error();
      e.file = o->in;
      throw DataError(e);
    }
    nlohmann::json out;
    out["candidates"] = nlohmann::json::array();
    for (const auto& c : r.value().candidates) {
      std::vector<long long> v;
      for (int i = 0; i < c.size(); ++i) v.push_back(static_cast<long long>(c(i)));
      out["candidates"].push_back(v);
    }
    out["sqnorm"] = r.value().sqnorm;
    out["ratio"] = dgpos::gnss::RatioTestValue(r.value());
    auto w = dgpos::io::WriteFileAtomic(o->out, out.dump(1) + "\n");
    if (!w) throw DataError(w.error());
    return 0;
  });
});
