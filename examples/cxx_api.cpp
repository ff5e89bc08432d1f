// examples/cxx_api.cpp: libwrsim from C++. wr_complex is std::complex<double> in C++
// (wrsim/common.h), so receptances come back as std::complex values.
// Prints the Table 2 receptance at 100 Hz, the Hertz static deflection under 25 kN and where
// the library looks for its data.
#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include <wrsim.h>

#define PI 3.14159265358979323846

int main()
{
    wr_tf tf;
    wr_tf_table2(&tf);
    std::complex<double> h = wr_tf_eval(&tf, 2.0 * PI * 100.0);
    wr_error err{};
    wr_track_model tm;
    wr_track_model_default(&tm, WR_TRACK_CONTINUOUS);
    std::vector<double> f(8);
    std::vector<wr_complex> alpha(8);
    wr_contact hertz;
    double u0_m = 0.0, K_t_N_m = 0.0;
    if (wr_track_sample_log(&tm, 50.0, 5000.0, 8, f.data(), alpha.data(), &err) ||
        wr_contact_hertz(WR_TABLE1_C_H, &hertz, &err) ||
        wr_contact_static(&hertz, 25e3, &u0_m, &K_t_N_m, &err)) {
        std::fprintf(stderr, "cxx_api: %s\n", err.msg);
        return 2;
    }
    std::printf("table2_100Hz_m_N %.10g %.10g\n", h.real(), h.imag());
    std::printf("continuous_50Hz_m_N %.10g %.10g\n", alpha[0].real(), alpha[0].imag());
    std::printf("u0_m %.10g\nK_t_N_m %.10g\n", u0_m, K_t_N_m);
    char path[4096];
    if (wr_rough_builtin_path("iso3095", nullptr, path, sizeof path, &err) == WR_OK)
        std::printf("iso3095_path %s\n", path); // $WRSIM_DATA, else the installed share/wrsim
    std::printf("version %s\n", WRSIM_VERSION);
    return 0;
}
