#define BOOST_TEST_MODULE inflate_unit
#include <boost/test/unit_test.hpp>
