#include "pgff/batch/batch_merge.h"

#include <fmt/format.h>

#include "pgff/common/error.h"

namespace pgff::batch {

BatchMergeOutcome MergeBatch(const std::filesystem::path& batch_dir, const nlohmann::json& summary) {
  BatchMergeOutcome outcome;
  outcome.out = batch_dir / "merged";
  for (const nlohmann::json& row : summary.value("logs", nlohmann::json::array())) {
    const std::string name = row.value("name", std::string());
    const std::string status = row.value("status", std::string());
    if (status == "complete") {
      outcome.merged.push_back(batch_dir / row.value("folder", name));
    } else {
      outcome.left_out.push_back(fmt::format("{}: {}", name, status));
    }
  }
  if (outcome.merged.size() < 2) {
    throw InputError(fmt::format("{}: --merge needs at least two complete logs ({} complete)", batch_dir.string(),
                                 outcome.merged.size()));
  }
  outcome.result = merge::MergeFolders(outcome.merged, outcome.out);
  return outcome;
}

}  // namespace pgff::batch
