// huge_pages.h — ask the kernel to back a large, not yet touched buffer with transparent huge
// pages. A full-frame descriptor matrix is ~70 MB: with 4 KiB pages its first touch costs
// ~17,000 page faults, a visible share of a whole `graspd describe` run. Advisory only: a
// kernel without THP (or with it disabled) simply ignores the request.
#pragma once

#include <cstddef>

namespace graspd {

void advise_huge_pages(void* data, std::size_t bytes);

}  // namespace graspd
