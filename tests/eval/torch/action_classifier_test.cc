#include "eval/torch/action_classifier.h"

#include <gtest/gtest.h>
#include <torch/types.h>
#include <torch/utils.h>

#include "pipeline/core/error.h"

namespace comand::eval_torch {
namespace {

// Three classes of 41 x 67 windows: noise plus a sine of 1, 2 or 3 cycles
// on channel 5, so only the temporal pattern tells them apart.
void ThreeClasses(int64_t n,
                  uint64_t seed,
                  torch::Tensor* x,
                  torch::Tensor* y) {
  torch::manual_seed(seed);
  *y = torch::arange(n) % 3;
  *x = 0.3 * torch::randn({n, 41, 67});
  const torch::Tensor t = torch::linspace(0, 2 * M_PI, 41);
  for (int64_t i = 0; i < n; ++i) {
    const double cycles = 1.0 + (*y)[i].item<int64_t>();
    (*x)[i].select(1, 5) += torch::sin(cycles * t);
  }
}

ActionClassifierOptions Tiny() {
  ActionClassifierOptions o;
  o.hidden = 24;
  o.steps = 150;
  o.batch_size = 32;
  o.lr = 3e-3;
  return o;
}

TEST(ActionClassifier, LearnsTemporalPatternsAndGeneralises) {
  at::set_num_threads(1);
  torch::Tensor x, y, x_new, y_new;
  ThreeClasses(120, 3, &x, &y);
  const ClassifierFit fit =
      TrainActionClassifier(x, y, 3, Tiny(), 11, torch::kCPU);
  EXPECT_LT(fit.final_loss, 0.5 * fit.first_loss);
  EXPECT_GE(fit.train_accuracy, 0.95);
  ThreeClasses(60, 4, &x_new, &y_new);  // fresh noise
  ActionClassifier model = fit.model;
  const std::vector<int64_t> p = PredictActions(model, x_new);
  int correct = 0;
  for (int64_t i = 0; i < 60; ++i) correct += p[i] == y_new[i].item<int64_t>();
  EXPECT_GE(correct, 54);
}

TEST(ActionClassifier, SameSeedSameModel) {
  at::set_num_threads(1);
  torch::Tensor x, y;
  ThreeClasses(60, 3, &x, &y);
  ActionClassifierOptions o = Tiny();
  o.steps = 20;
  const ClassifierFit a = TrainActionClassifier(x, y, 3, o, 5, torch::kCPU);
  const ClassifierFit b = TrainActionClassifier(x, y, 3, o, 5, torch::kCPU);
  const ClassifierFit c = TrainActionClassifier(x, y, 3, o, 6, torch::kCPU);
  EXPECT_EQ(a.final_loss, b.final_loss);
  EXPECT_NE(a.final_loss, c.final_loss);
}

TEST(ActionClassifier, RejectsEmptyOrOutOfRangeLabels) {
  torch::Tensor x, y;
  ThreeClasses(6, 3, &x, &y);
  EXPECT_THROW(TrainActionClassifier(x, y, 2, Tiny(), 1, torch::kCPU),
               InputError);
  EXPECT_THROW(TrainActionClassifier(torch::zeros({0, 41, 67}),
                                     torch::zeros({0}, torch::kInt64),
                                     3,
                                     Tiny(),
                                     1,
                                     torch::kCPU),
               InputError);
}

}  // namespace
}  // namespace comand::eval_torch
