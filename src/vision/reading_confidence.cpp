#include "librarian/vision/reading_confidence.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "librarian/common/error.h"
#include "librarian/vision/label_reader.h"

namespace librarian::vision {

ReadingEvidence evidence_of(const LabelReading& reading) {
  ReadingEvidence e;
  e.engine_confidence = reading.engine_confidence;
  e.least_character_confidence = reading.least_character_confidence;
  e.repair_cost = reading.repair_cost;
  e.readings_taken = reading.readings_taken;
  e.readings_agreeing = reading.readings_agreeing;
  e.text_height = reading.text_height;
  e.catalog_matched = reading.catalog_entry.has_value();
  e.catalog_cost = reading.catalog_cost;
  return e;
}

std::array<double, kConfidenceTerms> confidence_terms(const ReadingEvidence& e) {
  const double taken = std::max(1, e.readings_taken);
  return {1.0,
          std::clamp(e.engine_confidence, 0.0, 1.0),
          std::clamp(e.least_character_confidence, 0.0, 1.0),
          std::clamp(e.repair_cost, 0.0, 6.0),
          std::clamp(e.readings_agreeing / taken, 0.0, 1.0),
          1.0 / taken,
          std::log(std::max(1.0, e.text_height)),
          e.catalog_matched ? 1.0 : 0.0,
          e.catalog_matched ? std::clamp(e.catalog_cost, 0.0, 6.0) : 0.0};
}

double ConfidenceModel::probability(const ReadingEvidence& evidence) const {
  const std::array<double, kConfidenceTerms> terms = confidence_terms(evidence);
  double z = 0.0;
  for (std::size_t i = 0; i < kConfidenceTerms; ++i) z += weights[i] * terms[i];
  return 1.0 / (1.0 + std::exp(-z));
}

ConfidenceModel fit_confidence_model(const std::vector<ScoredEvidence>& samples, double ridge) {
  if (samples.empty()) throw InputError("confidence model: no scored readings to fit");
  if (!(ridge >= 0.0)) throw InputError("confidence model: the ridge must not be negative");
  constexpr int n = static_cast<int>(kConfidenceTerms);
  Eigen::MatrixXd x(static_cast<Eigen::Index>(samples.size()), n);
  Eigen::VectorXd y(static_cast<Eigen::Index>(samples.size()));
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const std::array<double, kConfidenceTerms> terms = confidence_terms(samples[i].evidence);
    for (int j = 0; j < n; ++j) x(static_cast<Eigen::Index>(i), j) = terms[static_cast<std::size_t>(j)];
    y(static_cast<Eigen::Index>(i)) = samples[i].right ? 1.0 : 0.0;
  }
  // the penalty on every weight but the bias; a little on the bias too, so that a set of all
  // right (or all wrong) readings still has a finite answer
  Eigen::VectorXd penalty = Eigen::VectorXd::Constant(n, std::max(ridge, 1e-9));
  penalty(0) = 1e-9;
  Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
  for (int iteration = 0; iteration < 100; ++iteration) {
    const Eigen::VectorXd p = (1.0 + (-(x * w).array()).exp()).inverse().matrix();
    const Eigen::VectorXd gradient = x.transpose() * (y - p) - penalty.cwiseProduct(w);
    const Eigen::VectorXd s = (p.array() * (1.0 - p.array())).matrix();
    Eigen::MatrixXd hessian = x.transpose() * (x.array().colwise() * s.array()).matrix();
    hessian.diagonal() += penalty;
    const Eigen::VectorXd step = hessian.ldlt().solve(gradient);
    w += step;
    if (step.lpNorm<Eigen::Infinity>() < 1e-10) break;
  }
  ConfidenceModel model;
  for (int j = 0; j < n; ++j) model.weights[static_cast<std::size_t>(j)] = w(j);
  return model;
}

// fitted by calibrate-confidence (ridge 1) on 987 readings of the development styles and
// scenes; docs/vision.md, The reading's probability
const ConfidenceModel& as_read_confidence_model() {
  static const ConfidenceModel model{{-2.44207, 1.79901, 1.17109, -1.46061, 3.92582, -1.67647, -0.149673, 0, 0}};
  return model;
}

const ConfidenceModel& with_catalog_confidence_model() {
  static const ConfidenceModel model{
      {-4.34795, 1.03571, 1.03654, 0.0589149, 0.923183, 1.60216, 0.50434, 4.27783, 0.0645177}};
  return model;
}

}  // namespace librarian::vision
