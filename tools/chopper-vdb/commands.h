/// @file commands.h
/// @brief The subcommands besides a single run and `batch` (batch.h): each parses its own
/// options (common_options.h for the shared ones) and returns its exit code.
#pragma once

/// `chopper-vdb fit-test -o DIR [options]`: the clearance calibration coupon. @p argv[0] is
/// "fit-test".
int fit_test_main(int argc, char** argv);

/// `chopper-vdb info INPUT [options]`: what was read from INPUT, as JSON. @p argv[0] is "info".
int info_main(int argc, char** argv);
