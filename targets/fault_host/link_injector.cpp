#include "targets/fault_host/link_injector.hpp"

namespace imb::fault {

template class BasicLinkInjector<WireFrame>;

}  // namespace imb::fault
