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
// `drogue locate --calib C --left L --right R --box x,y,w,h [--method M] [--debug DIR]`.
void AddLocateCommand(CLI::App& app);
// `drogue track DIR [--box-from-groundtruth] [--method M] [--out FILE.jsonl]`.
void AddTrackCommand(CLI::App& app);
// `drogue calib convert IN [--extrinsics F] [--image-size WxH] --out OUT` and `calib show FILE`.
void AddCalibCommand(CLI::App& app);
// `drogue calibrate --left 'GLOB' --right 'GLOB' --board COLSxROWS --square MM --out FILE`.
void AddCalibrateCommand(CLI::App& app);
// `drogue train-detector --out MODEL [--seed N]` / `--evaluate-only [--model M]`.
void AddTrainDetectorCommand(CLI::App& app);
// `drogue render --scenario NAME | --scenario-file F.yaml --out DIR [--seed N] [--calib C]`.
void AddRenderCommand(CLI::App& app);
// `drogue experiment [--out DIR] [--suite paper|hard|robustness] [--methods a,b]
//   [--frames-per-group N] [--factors f,g]`.
void AddExperimentCommand(CLI::App& app);
// `drogue diagnose DIR --results FILE.jsonl --scenario NAME [--seed N]`: the stage budget.
void AddDiagnoseCommand(CLI::App& app);

}  // namespace drogue
