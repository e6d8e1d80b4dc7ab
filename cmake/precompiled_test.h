// The test executables' precompiled header: the library's set plus GoogleTest.
#pragma once
#include "precompiled.h"
#include <gtest/gtest.h>
