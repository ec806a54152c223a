// The `drogue` command's subcommands. Each Add*Command registers one subcommand on the
// app: it maps flags onto library Options, calls Check(), calls one library function and
// prints the results (JSON on stdout, progress and logs on stderr).
#pragma once

#include <CLI/CLI.hpp>

namespace drogue {


}  // namespace drogue
