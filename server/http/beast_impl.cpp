// The one translation unit that compiles Asio and Beast; every other file includes only their
// declarations (separate compilation, set on the hstsim_http target).
#include <boost/asio/impl/src.hpp>
#include <boost/beast/src.hpp>
