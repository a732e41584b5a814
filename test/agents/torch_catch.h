// Include in place of <catch2/catch.hpp> in tests that use LibTorch: Debian's LibTorch pulls in
// glog, whose CHECK macro would shadow Catch2's.
#pragma once

#include <torch/torch.h>

#undef CHECK
#include <catch2/catch.hpp>
