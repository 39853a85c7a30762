// Prints the version of the installed aancf headers, for package_consumer.
#include <aancf/version.hpp>

#include <iostream>

int main() {
    std::cout << aancf::version_string << '\n';
    return 0;
}
