// The options of the commands that project points onto the MLS surface
// (smooth, resample): one definition of each.
#pragma once
#include <mlsurf/projection.h>

#include <set>
#include <string>

namespace mlsurf::cli {

class Arguments;

/// The value options the projection reads.
std::set<std::string> projection_value_options();
/// Their help, as `--help` prints it.
const char* projection_options_help();
/// The options given on the command line. \throws Error on a bad value
Projection_options parse_projection_options(const Arguments& args);

}  // namespace mlsurf::cli
