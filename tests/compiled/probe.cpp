// Compiled with netsketch::compiled (tests/CMakeLists.txt), as a tool that builds rigs is. This
// unit uses every function that library compiles, the way a unit that builds a rig does; the ctest
// compiled_setup (check_compiled_setup.cmake) reads its object: each must be left undefined there
// (the unit calls the library's copy rather than compiling its own), and the program must link
// (the library defines each). It fails when a set-up function becomes inline again, or when the
// headers' `extern template` list and src/compiled_setup.cpp's part.
#include <netsketch/deformation/offset.hpp>
#include <netsketch/deformation/thin_plate_spline.hpp>
#include <netsketch/pipeline/hierarchical_transfer.hpp>

#ifndef NETSKETCH_COMPILED_LEVELS
#error "tests/compiled/probe.cpp is built with netsketch::compiled"
#endif

namespace {

template <typename Level>
void prepare_level(const netsketch::TransferContext<typename Level::Scalar>& ctx,
                   const netsketch::ExampleDatabase<typename Level::Scalar>& db) {
  Level level;
  level.prepare(ctx, db);
}

template <typename S>
void set_up_every_level(const netsketch::RigInputs<S>& inputs) {
  using namespace netsketch;
  // A named settings object: g++ 12.2 stops with an internal error (check_noexcept_r) on a
  // TransferSettings{} temporary here, in a function template, with or without the library.
  const TransferSettings settings;
  const TransferContext<S> ctx(inputs, settings);
  prepare_level<StructureLevel<S>>(ctx, *inputs.database);
  prepare_level<ComponentLevel<Offset<S>>>(ctx, *inputs.database);
  prepare_level<ComponentLevel<ThinPlateSpline<S>>>(ctx, *inputs.database);
  prepare_level<ComponentRefinementLevel<Offset<S>>>(ctx, *inputs.database);
  prepare_level<ComponentRefinementLevel<ThinPlateSpline<S>>>(ctx, *inputs.database);
  prepare_level<RenderLevel<S>>(ctx, *inputs.database);
}

}  // namespace

int main(int argc, char**) {
  // Never run (the inputs are empty): the unit only has to call them.
  if (argc > 1000) {
    set_up_every_level(netsketch::RigInputs<float>{});
    set_up_every_level(netsketch::RigInputs<double>{});
  }
  return 0;
}
