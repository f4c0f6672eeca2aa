// `pgff batch ... --merge` (issue 24): the batch's complete folders as one multi-session map in
// DIR/merged (merge.h). Failed or stopped logs are left out and named.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pgff/merge/merge.h"

namespace pgff::batch {

struct BatchMergeOutcome {
  std::vector<std::filesystem::path> merged;  ///< the folders merged, in batch order
  std::vector<std::string> left_out;          ///< "<name>: <status>" of the others
  std::filesystem::path out;                  ///< DIR/merged
  merge::MergeResult result;
};

/// Merges the rows of `summary` (SummarizeBatch's batch.json) whose status is complete. Throws InputError
/// when fewer than two are.
BatchMergeOutcome MergeBatch(const std::filesystem::path& batch_dir, const nlohmann::json& summary);

}  // namespace pgff::batch
