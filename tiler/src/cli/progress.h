// How merian-tiler shows a run's progress (--progress): a line rewritten on a
// terminal, or JSON lines for batch logs (after tippecanoe's --json-progress).
#pragma once
#include <cstdio>
#include <string>

#include "merian/tiler.h"

namespace merian {

enum class ProgressMode { automatic, terminal, json, none };

// "auto" | "terminal" | "json" | "none" into `out`; false for anything else.
bool parse_progress_mode(const std::string& s, ProgressMode& out);

// Seconds left in the stage, from its rate so far (buildings for the leaves,
// tiles otherwise); negative when nothing is done yet.
double eta_seconds(const ProgressEvent& e);

// One JSON object, keys sorted, no newline: stage, done, total, buildings_done,
// buildings_total, elapsed_s, eta_s (null when unknown).
std::string progress_json(const ProgressEvent& e);

// The callback for `mode` writing to `out` (automatic: terminal if `out` is
// one, else nothing). JSON lines: the first and last report of every stage,
// and at most one a second between.
Progress make_progress(ProgressMode mode, std::FILE* out);

}  // namespace merian
