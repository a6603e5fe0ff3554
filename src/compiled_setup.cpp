// netsketch::compiled: the shipped levels' offline set-up (TransferContext's construction and
// every level's prepare(), most of what a unit that builds a rig compiles), instantiated once
// here for NETSKETCH_COMPILED_SCALAR (float or double: src/CMakeLists.txt compiles this file
// once for each, so the halves build in parallel). The headers declare the same list
// `extern template` for units built with NETSKETCH_COMPILED_LEVELS (docs/design.md,
// "Compiled set-up"); tests/compiled/ checks that such a unit compiles none of them.
#include <netsketch/deformation/offset.hpp>
#include <netsketch/deformation/thin_plate_spline.hpp>
#include <netsketch/model/example_database.hpp>
#include <netsketch/pipeline/component_level.hpp>
#include <netsketch/pipeline/component_refinement_level.hpp>
#include <netsketch/pipeline/render_level.hpp>
#include <netsketch/pipeline/structure_level.hpp>
#include <netsketch/pipeline/transfer_context.hpp>

#ifndef NETSKETCH_COMPILED_SCALAR
#error "src/compiled_setup.cpp: NETSKETCH_COMPILED_SCALAR (float or double) is set by src/CMakeLists.txt"
#endif

namespace netsketch {
inline namespace NETSKETCH_ABI {

using S = NETSKETCH_COMPILED_SCALAR;
template TransferContext<S>::TransferContext(const RigInputs<S>&, const TransferSettings&);
template void StructureLevel<S>::prepare(const TransferContext<S>&, const ExampleDatabase<S>&);
template void ComponentLevel<Offset<S>>::prepare(const TransferContext<S>&, const ExampleDatabase<S>&);
template void ComponentLevel<ThinPlateSpline<S>>::prepare(const TransferContext<S>&,
                                                          const ExampleDatabase<S>&);
template void ComponentRefinementLevel<Offset<S>>::prepare(const TransferContext<S>&,
                                                           const ExampleDatabase<S>&);
template void ComponentRefinementLevel<ThinPlateSpline<S>>::prepare(const TransferContext<S>&,
                                                                    const ExampleDatabase<S>&);
template void RenderLevel<S>::prepare(const TransferContext<S>&, const ExampleDatabase<S>&);

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
