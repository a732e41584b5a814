// The base of every env decorator: owns the wrapped env and forwards everything, so a decorator
// overrides only what it changes (OpenSpiel-style game transforms).
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>

#include "env/types.h"

namespace fullcycle::attacks {

class EnvDecorator : public env::Env {
 public:
  explicit EnvDecorator(std::unique_ptr<env::Env> inner) : inner_(std::move(inner)) {
    if (!inner_) throw std::invalid_argument("EnvDecorator: null env");
  }
  // Copies deep-copy the wrapped env (its state and random stream included).
  EnvDecorator(const EnvDecorator& other) : inner_(other.inner_->Clone()) {}
  EnvDecorator& operator=(const EnvDecorator&) = delete;

  env::ResetResult Reset(std::optional<std::uint64_t> seed) override { return inner_->Reset(seed); }
  env::StepResult Step(int action) override { return inner_->Step(action); }
  env::EnvSpec Spec() const override { return inner_->Spec(); }
  env::HighwayEnv* highway() override { return inner_->highway(); }
  void SaveCarriedState(env::StateWriter& out) const override { inner_->SaveCarriedState(out); }
  void LoadCarriedState(env::StateReader& in) override { inner_->LoadCarriedState(in); }

 protected:
  env::Env& inner() { return *inner_; }
  const env::Env& inner() const { return *inner_; }

 private:
  std::unique_ptr<env::Env> inner_;
};

}  // namespace fullcycle::attacks
