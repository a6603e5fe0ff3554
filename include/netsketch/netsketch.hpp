/// @file
/// Umbrella header: the whole public API (the io/ readers and writers stay separate).
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>

#include <netsketch/core/alignment.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/core/simplex_least_squares.hpp>
#include <netsketch/core/simplex_qp.hpp>
