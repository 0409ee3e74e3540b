#include "tactigrasp/quality/quality.hpp"

#include "tactigrasp/core/error.hpp"

namespace tg::quality {

const char* to_string(QualityStatus s) {
  switch (s) {
    case QualityStatus::ok: return "ok";
    case QualityStatus::not_force_closure: return "not_force_closure";
    case QualityStatus::lower_dimensional: return "lower_dimensional";
    case QualityStatus::too_large: return "too_large";
    case QualityStatus::invalid_input: return "invalid_input";
  }
  return "unknown";
}

void QualityOptions::validate() const {
  if (max_points < 1) throw Error("quality options: max_points must be >= 1");
  hull.validate();
}

namespace {

// The origin must be inside by more than the hull's tolerance to count as force closure.
void classify(QualityResult& r, double origin_distance, double tol) {
  if (origin_distance > tol) {
    r.status = QualityStatus::ok;
    r.epsilon = origin_distance;
  } else {
    r.status = QualityStatus::not_force_closure;
    r.epsilon = 0.0;
    r.message = "the origin is not strictly inside the wrench space";
  }
}

// Degenerate input the exact path could not resolve was joggled (HullOptions::max_joggles).
void note_joggle(QualityResult& r, int joggles) {
  if (joggles == 0) return;
  const char* size[] = {"", "1e-11", "1e-9", "1e-7", "1e-5"};
  r.message += std::string(r.message.empty() ? "" : "; ") +
               "degenerate input: computed on input joggled by " +
               (joggles < 5 ? size[joggles] : "more than 1e-5") + " of its size";
}

}  // namespace

QualityResult evaluate(const WrenchSet& w, const QualityOptions& options) {
  QualityResult r;
  r.points = static_cast<std::size_t>(w.cols());
  try {
    options.validate();
  } catch (const Error& e) {
    r.message = e.what();
    return r;
  }
  if (r.points > options.max_points) {
    r.status = QualityStatus::too_large;
    r.message = std::to_string(r.points) + " wrenches, over max_points = " +
                std::to_string(options.max_points);
    return r;
  }
  auto lower = [&](int dim, const std::string& msg) {
    r.status = QualityStatus::lower_dimensional;
    r.affine_dimension = dim;
    r.volume_computed = !options.epsilon_only;
    r.message = msg;
  };
  if (options.epsilon_only) {
    const NearestFacetResult<6> h = nearest_facet<6>(w, options.hull);
    r.affine_dimension = h.affine_dimension;
    r.facets = h.facets_built;
    if (h.status == HullStatus::lower_dimensional) {
      lower(h.affine_dimension, h.message);
    } else if (h.status != HullStatus::ok) {
      r.message = h.message;
    } else {
      classify(r, h.origin_distance, h.tolerance);
      note_joggle(r, h.joggles);
    }
    return r;
  }
  HullOptions ho = options.hull;
  ho.keep_facets = false;
  const HullResult<6> h = convex_hull<6>(w, ho);
  r.affine_dimension = h.affine_dimension;
  if (h.status == HullStatus::lower_dimensional) {
    lower(h.affine_dimension, h.message);
    return r;
  }
  if (h.status != HullStatus::ok) {
    r.message = h.message;
    return r;
  }
  r.facets = h.facet_count;
  r.volume = h.volume;
  r.volume_computed = true;
  classify(r, h.origin_distance, h.tolerance);
  note_joggle(r, h.joggles);
  return r;
}

QualityResult evaluate(std::span<const Contact> contacts, const WrenchOptions& wrench_options,
                       const QualityOptions& options) {
  const WrenchSetResult ws = build_wrench_set(contacts, wrench_options);
  if (ws.status != WrenchStatus::ok) {
    QualityResult r;
    r.status = ws.status == WrenchStatus::too_large ? QualityStatus::too_large
                                                    : QualityStatus::invalid_input;
    r.message = ws.message;
    return r;
  }
  return evaluate(ws.wrenches, options);
}

}  // namespace tg::quality
