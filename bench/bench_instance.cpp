/// \file bench_instance.cpp
/// One instantiation of ccr_bench's cases: CCR_BENCH_SCALAR (double or float) and
/// CCR_BENCH_SECTIONS (a section count, or ccr::Dynamic), set by bench/CMakeLists.txt.

#include "bench_cases.hpp"

template bool ccr_bench::run_case<CCR_BENCH_SCALAR, CCR_BENCH_SECTIONS>(const std::string&, int, ccr_bench::Kinds,
                                                                        const ccr_bench::Config&,
                                                                        ccr_bench::Result&);
