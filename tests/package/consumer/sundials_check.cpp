// Links aancf::sundials from the installed package: creates and frees an IDA
// solver with a serial vector and a dense linear solver. Exits 1 on failure.
#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_version.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <iostream>

int main() {
    SUNContext context = nullptr;
    if (SUNContext_Create(nullptr, &context) != 0) return 1;
    N_Vector y = N_VNew_Serial(3, context);
    SUNMatrix jacobian = SUNDenseMatrix(3, 3, context);
    SUNLinearSolver linear_solver = SUNLinSol_Dense(y, jacobian, context);
    void* ida = IDACreate(context);
    const bool ok = y && jacobian && linear_solver && ida;

    char version[32];
    SUNDIALSGetVersion(version, sizeof version);
    std::cout << "SUNDIALS " << version << " IDA " << (ok ? "created" : "FAILED") << '\n';

    IDAFree(&ida);
    SUNLinSolFree(linear_solver);
    SUNMatDestroy(jacobian);
    N_VDestroy(y);
    SUNContext_Free(&context);
    return ok ? 0 : 1;
}
