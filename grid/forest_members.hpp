// The forest's destructor and moves, defined where its Impl is complete: each backend's .cpp
// includes this inside namespace ignis::grid, after defining Forest<D>::Impl. Internal to
// grid/.
template <int D>
Forest<D>::~Forest() = default;
template <int D>
Forest<D>::Forest(Forest&&) noexcept = default;
template <int D>
Forest<D>& Forest<D>::operator=(Forest&&) noexcept = default;
