// The simulated sequences of `pgff bench`: generated into OUT/sequences/<name>/ like `pgff simulate`, and
// reused when OUT/sequences/<name>.params.json (written after the sequence) matches.
#pragma once

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "pgff/experiments/suite.h"

namespace pgff::experiments {

/// Everything the sequence depends on (not its name or table group), with the generator version and, for
/// a poses file, its size.
nlohmann::json SequenceParams(const SequenceSpec& spec);

/// Whether dir holds a complete sequence generated with these parameters.
bool SequenceReady(const std::filesystem::path& dir, const nlohmann::json& params);

/// (Re)generates the sequence; the parameters file is written last. Throws on failure.
void GenerateSequence(const SequenceSpec& spec, const std::filesystem::path& dir,
                      const nlohmann::json& params, int threads, bool quiet);

/// Deletes the sequence and its parameters file (SequenceReady is then false; GenerateSequence remakes it).
void RemoveSequence(const std::filesystem::path& dir);

/// Frames of the sequence: its manifest's count, or an estimate (10 Hz x duration; a whole route of
/// route_length_m at 8 m/s (vehicle) or 1.4 m/s plus 15 s of stops; the campus route's ~3600 frames for a
/// whole default route) before it exists.
std::size_t SequenceFrames(const std::filesystem::path& dir, const SequenceSpec& spec);

}  // namespace pgff::experiments
