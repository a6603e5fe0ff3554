/// @file
/// Umbrella header: the whole public API (the io/ readers and writers stay separate).
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/status.hpp>

#include <netsketch/core/alignment.hpp>
#include <netsketch/core/finite.hpp>
#include <netsketch/core/head_pose.hpp>
#include <netsketch/core/knn.hpp>
#include <netsketch/core/layout.hpp>
#include <netsketch/core/mean_face.hpp>
#include <netsketch/core/one_euro_filter.hpp>
#include <netsketch/core/random.hpp>
#include <netsketch/core/shape.hpp>
#include <netsketch/core/simplex_least_squares.hpp>
#include <netsketch/core/simplex_qp.hpp>
#include <netsketch/core/sketch.hpp>

#include <netsketch/deformation/concepts.hpp>
#include <netsketch/deformation/correspondence_spline.hpp>
#include <netsketch/deformation/kernels.hpp>
#include <netsketch/deformation/offset.hpp>
#include <netsketch/deformation/parabola.hpp>
#include <netsketch/deformation/parabola_offset.hpp>
#include <netsketch/deformation/radial_basis.hpp>
#include <netsketch/deformation/thin_plate_spline.hpp>
#include <netsketch/deformation/warp_folds.hpp>

#include <netsketch/model/active_shape_model.hpp>
#include <netsketch/model/blendshapes.hpp>
#include <netsketch/model/displacement_transfer.hpp>
#include <netsketch/model/evaluation.hpp>
#include <netsketch/model/example_database.hpp>
#include <netsketch/model/example_set.hpp>
#include <netsketch/model/face_matching.hpp>
#include <netsketch/model/morphable_model.hpp>
#include <netsketch/model/neighbour_examples.hpp>
#include <netsketch/model/net.hpp>
#include <netsketch/model/net_parameters.hpp>
#include <netsketch/model/parameter_selection.hpp>
#include <netsketch/model/simplex_reconstruction.hpp>

#include <netsketch/pipeline/component_level.hpp>
#include <netsketch/pipeline/component_nets.hpp>
#include <netsketch/pipeline/component_refinement_level.hpp>
#include <netsketch/pipeline/displacement_level.hpp>
#include <netsketch/pipeline/expression_frames.hpp>
#include <netsketch/pipeline/face_measures.hpp>
#include <netsketch/pipeline/face_parameters.hpp>
#include <netsketch/pipeline/frame_plausibility.hpp>
#include <netsketch/pipeline/hierarchical_transfer.hpp>
#include <netsketch/pipeline/identity_distance.hpp>
#include <netsketch/pipeline/live_transfer.hpp>
#include <netsketch/pipeline/performer.hpp>
#include <netsketch/pipeline/render_level.hpp>
#include <netsketch/pipeline/rest_pose.hpp>
#include <netsketch/pipeline/source_alignment.hpp>
#include <netsketch/pipeline/source_calibration.hpp>
#include <netsketch/pipeline/structure_level.hpp>
#include <netsketch/pipeline/transfer_context.hpp>
#include <netsketch/pipeline/transfer_rig.hpp>
