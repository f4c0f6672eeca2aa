// `pgff merge DIR... --out MERGED` (issue 24): parses and prints; the merge module does the work.
#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "commands.h"
#include "pgff/merge/merge.h"

namespace pgff::cli {

namespace {

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out;
  merge::MergeParams params;
};

void RunMergeCommand(const MergeArgs& a, Context& ctx) {
  std::vector<std::filesystem::path> dirs(a.dirs.begin(), a.dirs.end());
  const merge::MergeResult r = merge::MergeFolders(dirs, a.out, a.params);
  int accepted = 0;
  for (const merge::InterSessionLoop& l : r.loops) accepted += l.accepted;
  fmt::print("pgff merge: {} sessions, {} inter-session loops verified, {} accepted, {} component(s), {:.1f} s; "
             "written to {}\n",
             dirs.size(), r.loops.size(), accepted, r.components.size(), r.total_s, a.out);
  for (std::size_t s = 0; s < r.sessions.size(); ++s) {
    if (!r.sessions[s].T_first_session) fmt::print("pgff merge: session {} ({}) is disconnected\n", s, a.dirs[s]);
  }
  ctx.exit_code = 0;
}

}  // namespace

void AddMergeCommand(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<MergeArgs>();
  CLI::App* sub = app.add_subcommand("merge", "one multi-session map from several results folders");
  sub->add_option("dirs", a->dirs, "results folders of `pgff run` (the first one's frame is the map's)")
      ->required();
  sub->add_option("--out", a->out, "output folder")->required();
  sub->add_option("--min-loops", a->params.min_consistent_loops,
                  "verified loops that must agree on an alignment to connect two sessions")
      ->capture_default_str();
  sub->add_option("--max-verifications-per-pair", a->params.max_verifications_per_pair,
                  "registrations per session pair, the most similar candidates first (0: no cap)")
      ->capture_default_str();
  sub->add_option("--max-verifications-per-query", a->params.max_verifications_per_query,
                  "registrations per query keyframe, best first")
      ->capture_default_str();
  sub->add_option("--descriptor-margin", a->params.descriptor_margin,
                  "register only candidates within this of their query's best Scan Context similarity")
      ->capture_default_str();
  sub->add_option("--refine-voxel", a->params.refine_voxel_m,
                  "voxel size of the accepted loops' submap-to-submap refinement (m; 0: no refinement)")
      ->capture_default_str();
  sub->add_option("--refine-radius", a->params.refine_submap_radius_keyframes,
                  "keyframes either side of each end of a loop in its refinement submap")
      ->capture_default_str();
  sub->add_option("--refine-correspondence", a->params.refine_correspondence_m,
                  "ICP correspondence distance of the loop refinement (m)")
      ->capture_default_str();
  sub->add_option("--refine-normal-radius", a->params.refine_normal_radius_m,
                  "normal radius of the loop refinement clouds (m)")
      ->capture_default_str();
  sub->callback([a, &ctx] { RunMergeCommand(*a, ctx); });
}

}  // namespace pgff::cli
