/// @file
/// ComponentNets<Deformation>: one NET per component of the layout, fitted offline for a target
/// and applied per frame to a whole face (Eq. 12). Level 2 of both transfers uses it: the
/// paper's ComponentLevel after its correspondence maps, ComponentRefinementLevel after the
/// performer's displacement.
#pragma once

#include <netsketch/config.hpp>
#include <netsketch/core/knn.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/model/example_database.hpp>
#include <netsketch/model/net.hpp>
#include <netsketch/model/parameter_selection.hpp>
#include <netsketch/pipeline/transfer_context.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace netsketch {
inline namespace NETSKETCH_ABI {

/// Offline: per component of the layout, the database's pairs restricted to it
/// (ExampleDatabase::component), the candidates (TransferSettings::neighbours_per_label: the
/// union over labels of each label's component.k nearest neutral components), K and lambda by
/// cross-validation unless fixed or given per component, and the component's NET on the target.
/// Per frame: each component of a canonical face through its NET, in the component's
/// neutral-centred frame, written back in place. The NETs are the rig's and are only read; what a
/// frame changes (each QP's warm start and factor, the buffers) is a performer's State.
template <typename Deformation>
class ComponentNets {
 public:
  using Scalar = typename Deformation::Scalar;
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;
  using Reconstruction = typename NET<Deformation>::Reconstruction;

  /// One layout component's NET (not the layout's netsketch::Component, which names its points).
  struct ComponentNet {
    std::vector<int> points;
    Similarity<Scalar, 2> to_frame, from_frame;  // face canonical <-> component frame
    std::optional<NET<Deformation>> net;
    NETParameters parameters;
  };

  /// A performer's part, per component: a copy of its NET's QP (the copy a frame warm-starts
  /// and refactors; H and the examples are copied with it, a few KB) and the point buffers.
  struct State {
    struct PerComponent {
      Reconstruction reconstruction;
      Face in, out;
    };
    std::vector<PerComponent> components;
  };

  /// The label of the rest pairs prepare() adds when asked.
  static constexpr const char* rest_label = "rest";

  /// Allocates; throws netsketch::invalid_argument for an F_i that cannot be built or
  /// component_parameters of the wrong count. `with_rest`: the candidates also hold, for every
  /// identity of the database, its neutral face paired with itself (label rest_label, an F_i that
  /// moves nothing, so its synthesised example is the target's own neutral). Without them every
  /// synthesised example is a full expression and a face at rest, or half way to one, can only be
  /// reconstructed as a blend of full expressions: the motion's amplitude is compressed.
  void prepare(const TransferContext<Scalar>& ctx, const ExampleDatabase<Scalar>& database,
               bool with_rest = false) {
    const std::vector<NETParameters>& given = ctx.settings.component_parameters;
    if (!given.empty() && given.size() != ctx.layout.components.size())
      detail::raise_invalid_argument("component_parameters: expected one per component (" +
                                         std::to_string(ctx.layout.components.size()) + "), got " +
                                         std::to_string(given.size()),
                                     Status::size_mismatch);
    components_.clear();
    for (std::size_t c = 0; c < ctx.layout.components.size(); ++c) {
      const int index = static_cast<int>(c);
      const FramedFace<Scalar> target = database.component_frame(ctx.target_neutral, index);
      const ExampleSet<Scalar> pairs = database.component(index);
      const ExampleSet<Scalar> examples =
          candidates(ctx, with_rest ? with_rest_pairs(pairs) : pairs, target.face);
      ComponentNet comp;
      comp.points = ctx.layout.components[c].points;
      comp.to_frame = target.transform;
      comp.from_frame = target.transform.inverse();
      comp.parameters = ctx.settings.component;
      if (ctx.settings.neighbours_per_label) comp.parameters.k = examples.size();
      if (!given.empty()) {
        comp.parameters = given[c];
      } else if (ctx.settings.select_component_parameters) {
        // Per label the candidates are fixed: only lambda is chosen then.
        SelectionSettings grid = ctx.settings.selection;
        if (ctx.settings.neighbours_per_label) grid.k = {examples.size()};
        const Selection choice = select_parameters<Deformation>(examples, grid);
        comp.parameters = {choice.k, choice.lambda};
      }
      comp.parameters.k = std::min(comp.parameters.k, examples.size());
      comp.net.emplace(examples, target.face, comp.parameters);
      components_.push_back(std::move(comp));
    }
  }

  /// A performer's State: each NET's QP as the NET built it (a cold start). Allocates.
  State make_state() const {
    State state;
    for (const ComponentNet& comp : components_) {
      Face buffer = Face::Zero(2, static_cast<Eigen::Index>(comp.points.size()));
      state.components.push_back({comp.net->reconstruction(), buffer, buffer});
    }
    return state;
  }

  /// Per frame: every component's points of `face` replaced by the NET reconstruction of the
  /// same points of `moved` (both canonical, 2 x points; a point two components share ends with
  /// the later one's), with a performer's `state` (make_state()). Points of no component are
  /// left as they are. Never allocates, never throws; `face` is partly written on error.
  [[nodiscard]] Status refine(const Face& moved, Face& face, State& state) const noexcept {
    if (moved.cols() != face.cols() || state.components.size() != components_.size())
      return Status::size_mismatch;
    for (std::size_t c = 0; c < components_.size(); ++c) {
      const ComponentNet& comp = components_[c];
      typename State::PerComponent& own = state.components[c];
      for (std::size_t j = 0; j < comp.points.size(); ++j)
        own.in.col(static_cast<Eigen::Index>(j)) = moved.col(comp.points[j]);
      Status s = comp.to_frame.apply(own.in, own.in);
      if (s != Status::ok) return s;
      s = own.reconstruction.reconstruct(own.in, own.out);  // Eq. 12
      if (s != Status::ok) return s;
      s = comp.from_frame.apply(own.out, own.out);
      if (s != Status::ok) return s;
      for (std::size_t j = 0; j < comp.points.size(); ++j)
        face.col(comp.points[j]) = own.out.col(static_cast<Eigen::Index>(j));
    }
    return Status::ok;
  }

  const std::vector<ComponentNet>& components() const noexcept { return components_; }

 private:
  static ExampleSet<Scalar> with_rest_pairs(const ExampleSet<Scalar>& pairs) {
    ExampleSet<Scalar> out = pairs;
    std::set<std::string> seen;
    for (Eigen::Index i = 0; i < pairs.size(); ++i) {
      if (!seen.insert(pairs.identity(i)).second) continue;
      out.add(pairs.identity(i), rest_label, pairs.neutral(i), pairs.neutral(i));
    }
    return out;
  }

  // The union over labels of each label's component.k nearest neutral components, when
  // neighbours_per_label; else every pair.
  static ExampleSet<Scalar> candidates(const TransferContext<Scalar>& ctx,
                                       const ExampleSet<Scalar>& all, const Face& target) {
    if (!ctx.settings.neighbours_per_label) return all;
    const Eigen::Index k = ctx.settings.component.k;
    std::vector<Eigen::Index> keep;
    for (const std::string& label : all.labels()) {
      std::vector<Eigen::Index> members;
      for (Eigen::Index i = 0; i < all.size(); ++i)
        if (all.label(i) == label) members.push_back(i);
      const ExampleSet<Scalar> of_label = all.subset(members);
      const Neighbours nn = nearest_neighbours(of_label.neutral_matrix(), as_flat(target),
                                               std::min<Eigen::Index>(k, of_label.size()));
      for (Eigen::Index j : nn.index) keep.push_back(members[static_cast<std::size_t>(j)]);
    }
    return all.subset(keep);
  }

  std::vector<ComponentNet> components_;
};

}  // namespace NETSKETCH_ABI
}  // namespace netsketch
