#pragma once
// std::visit with a set of lambdas: std::visit(Overloaded{[](const Box&) {...}, ...}, shape).

namespace dcgplan {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace dcgplan
