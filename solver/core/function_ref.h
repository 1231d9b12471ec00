// FunctionRef: a non-owning, non-allocating reference to a callable, so that parallel.h can take
// lambdas without exposing TBB templates to the passes (the callable must outlive the call).
#pragma once

#include <type_traits>
#include <utility>

namespace sph {

template <class Signature>
class FunctionRef;

/// Non-owning reference to any callable with the given signature.
template <class R, class... Args>
class FunctionRef<R(Args...)> {
 public:
  template <class F, class = std::enable_if_t<!std::is_same_v<std::decay_t<F>, FunctionRef>>>
  FunctionRef(F&& inFn) noexcept  // NOLINT: implicit on purpose, like std::function_ref
      : m_object(const_cast<void*>(static_cast<const void*>(&inFn))),
        m_call([](void* inObject, Args... inArgs) -> R {
          return (*static_cast<std::add_pointer_t<F>>(inObject))(std::forward<Args>(inArgs)...);
        }) {}

  R operator()(Args... inArgs) const { return m_call(m_object, std::forward<Args>(inArgs)...); }

 private:
  void* m_object;
  R (*m_call)(void*, Args...);
};

}  // namespace sph
