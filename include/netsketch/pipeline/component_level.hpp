/// @file
/// ComponentLevel<Deformation>: level 2 of the hierarchy, the components moved by
/// thin-plate-spline correspondence maps (Eq. 11) and refined by NET (Eq. 12).
#pragma once

#include <netsketch/deformation/offset.hpp>
#include <netsketch/deformation/thin_plate_spline.hpp>
#include <netsketch/errors.hpp>
#include <netsketch/model/net.hpp>
#include <netsketch/model/parameter_selection.hpp>
#include <netsketch/pipeline/correspondence_spline.hpp>
#include <netsketch/pipeline/transfer_context.hpp>

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace netsketch {

/// Offline: T_neu (source neutral curve samples -> target neutral curve samples) applied to the
/// source neutral landmarks, and one NET<Deformation> per component of the layout (its examples
/// from ExampleDatabase::component, K and lambda by cross-validation per component unless fixed
/// or given per component in TransferSettings::component_parameters).
/// Per frame: T_exp (the frame's curve samples -> level 1's target samples), Eq. 11
///   W_tar_exp = W_tar_neu + T_exp(W_sou_exp) - T_neu(W_sou_neu),
/// then each component through its NET (Eq. 12), in the component's neutral-centred frame.
/// Needs StructureLevel before it (its curve samples).
///
/// The default F_i is the Offset, not the paper's TPS: dlib gives closed lips as coincident
/// inner-lip points, and a TPS (a function of position) moves coincident points together, so
/// TPS examples can never open a closed mouth. Measured on the Pexels performance with a London
/// target: the largest mouth opening (inner lips / eye distance) reached 0.08 with TPS F_i and
/// 0.21 with Offset F_i, against the performer's 0.22 (docs/results.md).
template <typename Deformation = Offset<double>>
class ComponentLevel {
 public:
  using Scalar = typename Deformation::Scalar;
  using Face = Shape<Scalar, Eigen::Dynamic, 2>;
  static constexpr int level = 2;

  struct Component {
    std::vector<int> points;
    Similarity<Scalar, 2> to_frame, from_frame;  // face canonical <-> component frame
    std::optional<NET<Deformation>> net;
    Face in, out;
    NETParameters parameters;
  };

  /// Allocates; throws netsketch::invalid_argument for an F_i that cannot be built or a spline
  /// that cannot be fitted on the neutral curves.
  void prepare(const TransferContext<Scalar>& ctx, TransferFrame<Scalar>&) {
    const Eigen::Index samples = ctx.sample_count();
    const Face source_samples = ctx.sample_curves(ctx.source_known[0]);
    const Face target_samples = ctx.sample_curves(ctx.target_neutral);
    CorrespondenceSpline<Scalar> neutral_map(samples, ctx.settings.curve_regularization);
    Status s = neutral_map.fit(source_samples, target_samples);
    mapped_neutral_.setZero(2, ctx.layout.point_count);
    if (s == Status::ok) s = neutral_map.apply(ctx.source_known[0], mapped_neutral_);
    if (s != Status::ok)
      detail::raise_invalid_argument("level 2: T_neu: " + std::string(to_string(s)), s);
    spline_.emplace(samples, ctx.settings.curve_regularization);
    mapped_.setZero(2, ctx.layout.point_count);
    moved_.setZero(2, ctx.layout.point_count);

    const std::vector<NETParameters>& given = ctx.settings.component_parameters;
    if (!given.empty() && given.size() != ctx.layout.components.size())
      detail::raise_invalid_argument("component_parameters: expected one per component (" +
                                         std::to_string(ctx.layout.components.size()) + "), got " +
                                         std::to_string(given.size()),
                                     Status::size_mismatch);
    components_.clear();
    for (std::size_t c = 0; c < ctx.layout.components.size(); ++c) {
      const int index = static_cast<int>(c);
      const FramedFace<Scalar> target = ctx.database->component_frame(ctx.target_neutral, index);
      const ExampleSet<Scalar> examples =
          candidates(ctx, ctx.database->component(index), target.face);
      Component comp;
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
      comp.in.setZero(2, static_cast<Eigen::Index>(comp.points.size()));
      comp.out = comp.in;
      components_.push_back(std::move(comp));
    }
  }

  /// Per frame. Never allocates, never throws.
  [[nodiscard]] Status step(const TransferContext<Scalar>& ctx, TransferFrame<Scalar>& frame) noexcept {
    Status s = spline_->fit(frame.source_samples, frame.target_samples);
    if (s != Status::ok) return s;
    s = spline_->apply(frame.source, mapped_);
    if (s != Status::ok) return s;
    moved_ = ctx.target_neutral + mapped_ - mapped_neutral_;  // Eq. 11
    frame.face = moved_;
    if (!ctx.settings.refine_components) return Status::ok;
    for (Component& comp : components_) {
      for (std::size_t j = 0; j < comp.points.size(); ++j)
        comp.in.col(static_cast<Eigen::Index>(j)) = moved_.col(comp.points[j]);
      s = comp.to_frame.apply(comp.in, comp.in);
      if (s != Status::ok) return s;
      s = comp.net->reconstruct(comp.in, comp.out);  // Eq. 12
      if (s != Status::ok) return s;
      s = comp.from_frame.apply(comp.out, comp.out);
      if (s != Status::ok) return s;
      for (std::size_t j = 0; j < comp.points.size(); ++j)
        frame.face.col(comp.points[j]) = comp.out.col(static_cast<Eigen::Index>(j));
    }
    return Status::ok;
  }

  const std::vector<Component>& components() const noexcept { return components_; }

 private:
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

  std::optional<CorrespondenceSpline<Scalar>> spline_;
  Face mapped_neutral_, mapped_, moved_;
  std::vector<Component> components_;
};

}  // namespace netsketch
