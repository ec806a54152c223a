// The `drogue` command's subcommands. Each Add*Command registers one subcommand on the
// app: it maps flags onto library Options, calls Check(), calls one library function and
// prints the results (JSON on stdout, progress and logs on stderr).
#pragma once

#include <CLI/CLI.hpp>

namespace drogue {

// `drogue eval DIR --results FILE.jsonl [--json]`: accuracy against DIR/groundtruth.csv.
void AddEvalCommand(CLI::App& app);
// `drogue match IMG1 IMG2 [--rectified] [--features N] [--no-gms] [--min/max-disparity D]`.
void AddMatchCommand(CLI::App& app);
// `drogue render --scenario NAME | --scenario-file F.yaml --out DIR [--seed N] [--calib C]`.
void AddRenderCommand(CLI::App& app);

}  // namespace drogue
