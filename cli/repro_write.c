/*
 * The result set of `wrsim reproduce`, from the library's wr_repro_result: each figure's
 * tables as CSV (the column names as the header row; values with the column's printf
 * conversion, NAN as an empty cell), its editable gnuplot script (the plot commands below,
 * one function per figure, between repro_gp_begin and repro_gp_end), and table2.csv and
 * table2.md. Presentation only: every number comes from the library.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "repro.h"

/* A number a figure's plot needs (NAN if the library did not give it). */
static double fig_value(const wr_repro_figure *f, const char *name)
{
    for (int i = 0; i < f->nvalues; i++)
        if (!strcmp(f->values[i].name, name)) return f->values[i].value;
    return NAN;
}

void repro_table_csv(FILE *fp, const wr_table *t)
{
    for (int c = 0; c < t->ncols; c++) {
        if (c) fputc(',', fp);
        fputs(t->cols[c].name, fp);
    }
    fputc('\n', fp);
    for (int r = 0; r < t->nrows; r++) {
        for (int c = 0; c < t->ncols; c++) {
            if (c) fputc(',', fp);
            if (t->cols[c].is_text) {
                repro_csv_field(fp, wr_table_text(t, r, c));
                continue;
            }
            double v = wr_table_value(t, r, c);
            if (!isnan(v)) fprintf(fp, t->cols[c].format, v);
        }
        fputc('\n', fp);
    }
}

/* ---- the gnuplot scripts ---- */

static void gp_fig02(FILE *gp, const wr_repro_figure *f, const repro_ctx *c)
{
    (void)c;
    (void)f;
    fprintf(gp,
            "set multiplot layout 2,1 title 'TM 852 Fig. 2 (wrsim): point receptance of an "
            "infinite track'\n"
            "set logscale x\nset xrange [50:5000]\nset format x '%%g'\n"
            "set xlabel 'frequency (Hz)'\n"
            "set title '(a) magnitude'\nset logscale y\nset format y '10^{%%L}'\n"
            "set ylabel 'receptance (m/N)'\nset key bottom left\n"
            "plot 'fig02.csv' using 'f_Hz':'continuous_mag_m_N' with lines lt 1 "
            "title 'continuously supported track', \\\n"
            "     '' using 'f_Hz':'discrete_midspan_mag_m_N' with lines lt 2 dt 1 lw 1 "
            "title 'discretely supported, force at mid-span'\n"
            "set title '(b) phase'\nunset logscale y\nset format y '%%g'\n"
            "set ylabel 'phase (degrees)'\nset yrange [-180:0]\nset ytics 45\n"
            "set key bottom left\n"
            "plot 'fig02.csv' using 'f_Hz':'continuous_phase_deg' with lines lt 1 "
            "title 'continuously supported track', \\\n"
            "     '' using 'f_Hz':'discrete_midspan_phase_deg' with lines lt 2 dt 1 lw 1 "
            "title 'discretely supported, force at mid-span'\n"
            "unset multiplot\n");
}

static void gp_fig03(FILE *gp, const wr_repro_figure *f, const repro_ctx *c)
{
    (void)c;
    (void)f;
    fprintf(gp,
            "set multiplot layout 2,1 title 'TM 852 Fig. 3 (wrsim): infinite track and the "
            "equivalent MDOF model'\n"
            "set logscale x\nset xrange [50:5000]\nset format x '%%g'\n"
            "set xlabel 'frequency (Hz)'\n"
            "set title '(a) magnitude'\nset logscale y\nset format y '10^{%%L}'\n"
            "set ylabel 'receptance (m/N)'\nset key bottom left\n"
            "plot 'fig03.csv' using 'f_Hz':'continuous_mag_m_N' with lines lt 1 "
            "title 'infinite continuously supported track', \\\n"
            "     '' using 'f_Hz':'table2_mag_m_N' with lines lt 2 "
            "title 'MDOF model H(s), Table 2', \\\n"
            "     '' using 'f_Hz':'refit_mag_m_N' with lines lt 3 lw 1 "
            "title 'wrsim refit (m = 3, n = 4)'\n"
            "set title '(b) phase'\nunset logscale y\nset format y '%%g'\n"
            "set ylabel 'phase (degrees)'\nset yrange [-180:0]\nset ytics 45\n"
            "set key bottom left\n"
            "plot 'fig03.csv' using 'f_Hz':'continuous_phase_deg' with lines lt 1 "
            "title 'infinite continuously supported track', \\\n"
            "     '' using 'f_Hz':'table2_phase_deg' with lines lt 2 "
            "title 'MDOF model H(s), Table 2', \\\n"
            "     '' using 'f_Hz':'refit_phase_deg' with lines lt 3 lw 1 "
            "title 'wrsim refit (m = 3, n = 4)'\n"
            "unset multiplot\n");
}

static void gp_fig04(FILE *gp, const wr_repro_figure *f, const repro_ctx *c)
{
    (void)c;
    (void)f;
    fprintf(gp,
            "set title 'Fig. 4: assumed roughness amplitude (harmonic excitation)'\n"
            "set logscale xy\nset xrange [50:5000]\nset format x '%%g'\nset format y '%%g'\n"
            "set xlabel 'frequency (Hz)'\nset ylabel 'roughness amplitude (µm)'\n"
            "plot 'fig04.csv' using 'f_Hz':'amplitude_um' with lines lt 1 "
            "title 'R = 10 µm × (1000 Hz / f)', \\\n"
            "     '' using 'f_Hz':'amplitude_3x_um' with lines lt 3 title '3 × (Fig. 5b)'\n");
}

static void gp_fig05(FILE *gp, const wr_repro_figure *f, const repro_ctx *c)
{
    (void)c;
    (void)f;
    fprintf(gp,
            "# one style per case in both panels: colour = load (and 3x roughness), solid =\n"
            "# non-linear (time domain), dashed = linear (eq. 1); filled circles mark the\n"
            "# frequencies where the non-linear contact is lost for part of the period\n"
            "set style line 11 lc rgb '#7d3c98' lw 2 dt 1\nset style line 12 lc rgb '#7d3c98' lw 2 dt 2\n"
            "set style line 13 lc rgb '#0b3d91' lw 2 dt 1\nset style line 14 lc rgb '#0b3d91' lw 2 dt 2\n"
            "set style line 15 lc rgb '#d68910' lw 2 dt 1\n"
            "set style line 16 lc rgb '#000000' pt 7 ps 1.0\n"
            "loc(c, y) = column(c) > 0 ? column(y) : NaN\n"
            "set multiplot layout 2,1 title 'TM 852 Fig. 5 (wrsim): harmonic roughness of "
            "Fig. 4 amplitude'\n"
            "set lmargin at screen 0.11\nset rmargin at screen 0.97\n"
            "set logscale x\nset xrange [50:5000]\nset format x '%%g'\n"
            "set xlabel 'frequency (Hz)'\n"
            "set title '(a) maximum dynamic contact force (peak − W)'\n"
            "set logscale y\nset format y '%%g'\nset ylabel 'max dynamic force (kN)'\n"
            "set key bottom left\n"
            "plot 'fig05.csv' using 'f_Hz':(column('F_lin_eq1_50kN_N')/1e3) with lines ls 12 "
            "title 'linear (eq. 1), W = 50 kN', \\\n"
            "     '' using 'f_Hz':(column('F_nl_50kN_N')/1e3) with lines ls 11 "
            "title 'non-linear, W = 50 kN', \\\n"
            "     '' using 'f_Hz':(column('F_lin_eq1_25kN_N')/1e3) with lines ls 14 "
            "title 'linear (eq. 1), W = 25 kN', \\\n"
            "     '' using 'f_Hz':(column('F_nl_25kN_N')/1e3) with lines ls 13 "
            "title 'non-linear, W = 25 kN', \\\n"
            "     '' using 'f_Hz':(loc('loss_of_contact_25kN_percent', 'F_nl_25kN_N')/1e3) "
            "with points ls 16 title 'loss of contact'\n"
            "set title '(b) ratio of the non-linear to the linear force'\n"
            "unset logscale y\nset ylabel 'NL / L'\nset key top right\n"
            "plot 'fig05.csv' using 'f_Hz':'ratio_nl_lin_50kN' with lines ls 11 "
            "title 'W = 50 kN', \\\n"
            "     '' using 'f_Hz':'ratio_nl_lin_25kN' with lines ls 13 title 'W = 25 kN', \\\n"
            "     '' using 'f_Hz':'ratio_nl_lin_50kN_3x' with lines ls 15 "
            "title 'W = 50 kN, 3 × roughness', \\\n"
            "     '' using 'f_Hz':(loc('loss_of_contact_25kN_percent', 'ratio_nl_lin_25kN')) "
            "with points ls 16 title 'loss of contact', \\\n"
            "     '' using 'f_Hz':(loc('loss_of_contact_50kN_3x_percent', 'ratio_nl_lin_50kN_3x')) "
            "with points ls 16 notitle\n"
            "unset multiplot\n");
}

static void gp_fig_history(FILE *gp, const wr_repro_figure *f, const repro_ctx *c)
{
    const char *id = f->id;
    int fignum = id[4] - '0', with_harm = !strcmp(id, "fig06");
    double f_Hz = fig_value(f, "f_Hz");
    (void)c;
    fprintf(gp,
            "set multiplot layout %d,1 title 'TM 852 Fig. %d (wrsim): W = 25 kN, "
            "harmonic roughness at %g Hz'\n"
            "set xlabel 'time (ms)'\nset key top right horizontal\n"
            "set autoscale xfix\nset offsets 0, 0, graph 0.25, 0\n"
            "set title '(a) contact force'\nset ylabel 'contact force (kN)'\n"
            "plot '%s.csv' using 't_ms':'force_nl_kN' with lines lt 1 title 'non-linear contact', \\\n"
            "     '' using 't_ms':'force_lin_kN' with lines lt 2 title 'linear contact', \\\n"
            "     25 with lines lt 7 lw 1 dt 2 title 'static load W'\n",
            with_harm ? 4 : 3, fignum, f_Hz, id);
    if (with_harm)
        fprintf(gp,
                "set title '(b) frequency components of the non-linear contact force'\n"
                "set xlabel 'frequency (Hz)'\nset ylabel 'amplitude (N)'\nset logscale y\n"
                "set format y '10^{%%L}'\nset boxwidth %g\nset style fill solid 0.6\n"
                "unset key\nset offsets 0, 0, 0, 0\nset xrange [0:%g]\nset xtics %g\n"
                "plot '%s_harmonics.csv' using 'f_Hz':'amplitude_nl_N' with boxes lt 1 "
                "notitle, \\\n"
                "     '' using 'f_Hz':'amplitude_nl_N':(sprintf('%%.1f %%%%', "
                "column('percent_of_1f_nl'))) with labels offset 0,1 notitle\n"
                "unset logscale y\nset format y '%%g'\nset xrange [*:*]\nset xtics autofreq\n"
                "set autoscale xfix\nset offsets 0, 0, graph 0.25, 0\nset key\n"
                "set xlabel 'time (ms)'\n",
                0.35 * f_Hz, (WR_HARMONIC_NHARM + 0.7) * f_Hz, f_Hz, id);
    fprintf(gp,
            "set title '(%c) roughness input and dynamic contact deflection'\n"
            "set ylabel 'displacement (µm)'\n"
            "plot '%s.csv' using 't_ms':'roughness_um' with lines lt 1 title 'roughness input', \\\n"
            "     '' using 't_ms':'deflection_dyn_nl_um' with lines lt 2 "
            "title 'contact deflection u − u_0'\n"
            "set title '(%c) wheel and rail displacements (dynamic part)'\n"
            "plot '%s.csv' using 't_ms':'wheel_dyn_nl_um' with lines lt 1 title 'wheel', \\\n"
            "     '' using 't_ms':'rail_dyn_nl_um' with lines lt 3 title 'rail'\n"
            "unset multiplot\n",
            with_harm ? 'c' : 'b', id, with_harm ? 'd' : 'c', id);
}

static void gp_fig09(FILE *gp, const wr_repro_figure *f, const repro_ctx *c)
{
    (void)c;
    (void)f;
    fprintf(gp,
            "set multiplot layout 2,1 title 'TM 852 Fig. 9 (wrsim): non-linear Hertz contact "
            "and its tangent linearisations'\n"
            "set xlabel 'contact deflection u (µm)'\nset xrange [0:150]\nset key top left\n"
            "set title '(a) contact force-deflection relation'\n"
            "set ylabel 'contact force (kN)'\nset yrange [0:*]\n"
            "plot 'fig09.csv' using 'deflection_um':'force_hertz_kN' with lines lt 1 "
            "title 'Hertz f = C_H u^{3/2}', \\\n"
            "     '' using 'deflection_um':'force_lin_25kN_kN' with lines lt 4 "
            "title 'tangent at W = 25 kN', \\\n"
            "     '' using 'deflection_um':'force_lin_50kN_kN' with lines lt 2 "
            "title 'tangent at W = 50 kN', \\\n"
            "     'fig09_static.csv' using 'u0_um':'load_kN' with points pt 7 ps 1.2 "
            "lc rgb 'black' title 'static points (u_0, W)'\n"
            "set title '(b) ratio of the non-linear to the linear contact force'\n"
            "set ylabel 'f_{Hertz} / f_{linear}'\nset yrange [0.8:2]\nset key top right\n"
            "plot 'fig09.csv' using 'deflection_um':'ratio_nl_lin_25kN' with lines lt 4 "
            "title 'W = 25 kN', \\\n"
            "     '' using 'deflection_um':'ratio_nl_lin_50kN' with lines lt 2 title 'W = 50 kN'\n"
            "unset multiplot\n");
}

static void gp_fig10(FILE *gp, const wr_repro_figure *f, const repro_ctx *c)
{
    (void)c;
    (void)f;
    fprintf(gp,
            "set multiplot layout 2,1 title 'TM 852 Fig. 10 (wrsim)'\n"
            "set logscale x\nset xrange [50:5000]\nset format x '%%g'\n"
            "set xlabel 'frequency (Hz)'\n"
            "set title '(a) receptances of the wheel, the track and the contact (1/K_t)'\n"
            "set logscale y\nset format y '10^{%%L}'\nset ylabel 'receptance magnitude (m/N)'\n"
            "set key top right\n"
            "plot 'fig10.csv' using 'f_Hz':'rail_receptance_m_N' with lines lt 1 "
            "title 'rail (Table 2 H)', \\\n"
            "     '' using 'f_Hz':'wheel_receptance_m_N' with lines lt 2 title 'wheel', \\\n"
            "     '' using 'f_Hz':'contact_50kN_m_N' with lines lt 3 "
            "title 'contact 1/K_t, W = 50 kN', \\\n"
            "     '' using 'f_Hz':'contact_25kN_m_N' with lines lt 4 "
            "title 'contact 1/K_t, W = 25 kN'\n"
            "set title '(b) dynamic contact deflection / roughness, W = 50 kN'\n"
            "unset logscale y\nset format y '%%g'\nset ylabel 'deflection / roughness'\n"
            "set key bottom right\nset yrange [0:1.4]\n"
            "plot 'fig10.csv' using 'f_Hz':'deflection_ratio_lin_50kN' with lines lt 1 "
            "title 'linear contact (eq. 1)', \\\n"
            "     'fig10_td.csv' using 'f_Hz':'deflection_ratio_nl_50kN' with linespoints lt 2 "
            "pt 6 ps 0.6 title 'non-linear contact', \\\n"
            "     'fig10.csv' using 'f_Hz':'deflection_ratio_lin_25kN' with lines lt 7 lw 1 "
            "dt 2 title 'linear, W = 25 kN (not in paper)'\n"
            "unset multiplot\n");
}

static void gp_fig11(FILE *gp, const wr_repro_figure *f, const repro_ctx *c)
{
    (void)c;
    (void)f;
    fprintf(gp,
            "set title \"TM 852 Fig. 11 — RECONSTRUCTED roughness spectra (model.md §5.4), not "
            "the paper's data\"\n"
            "set logscale x\nset xrange [40:6300]\nset format x '%%g'\n"
            "set xtics ('50' 50, '100' 100, '200' 200, '500' 500, '1000' 1000, '2000' 2000, "
            "'5000' 5000)\n"
            "set xlabel 'one-third octave band centre frequency (Hz)'\n"
            "set ylabel 'roughness level (dB re 1 µm)'\nset key bottom left\n"
            "plot 'fig11.csv' using 'f_centre_Hz':'tread_braked_dB_re_1um' with linespoints lt 1 "
            "pt 2 title 'cast-iron block braked wheel, good track, 100 km/h', \\\n"
            "     '' using 'f_centre_Hz':'intermediate_dB_re_1um' with linespoints lt 3 pt 1 "
            "title 'intermediate', \\\n"
            "     '' using 'f_centre_Hz':'corrugated_dB_re_1um' with linespoints lt 2 pt 3 "
            "title 'corrugated rail, 140 km/h', \\\n"
            "     '' using 'f_centre_Hz':'extreme_dB_re_1um' with linespoints lt 4 pt 6 "
            "title 'extreme (2 × corrugated)'\n");
}

static void gp_fig12(FILE *gp, const wr_repro_figure *f, const repro_ctx *c)
{
    (void)c;
    (void)f;
    fprintf(gp,
            "set multiplot layout 3,1 title 'TM 852 Fig. 12 (wrsim): random roughness "
            "(RECONSTRUCTED corrugated spectrum), W = 25 kN, non-linear contact'\n"
            "set xlabel 'time (ms)'\nset autoscale xfix\nset key top right horizontal\n"
            "set offsets 0, 0, graph 0.2, 0\n"
            "set title '(a) contact force'\nset ylabel 'contact force (kN)'\n"
            "plot 'fig12.csv' using 't_ms':'force_kN' with lines lt 1 lw 1 title 'non-linear "
            "contact force', \\\n"
            "     25 with lines lt 7 lw 1 dt 2 title 'static load W'\n"
            "set title '(b) roughness input and dynamic contact deflection'\n"
            "set ylabel 'displacement (µm)'\n"
            "plot 'fig12.csv' using 't_ms':'roughness_um' with lines lt 1 lw 1 "
            "title 'roughness input', \\\n"
            "     '' using 't_ms':'deflection_dyn_um' with lines lt 5 lw 1 "
            "title 'contact deflection u − u_0'\n"
            "set title '(c) wheel and rail displacements (dynamic part)'\n"
            "plot 'fig12.csv' using 't_ms':'wheel_dyn_um' with lines lt 1 lw 1 title 'wheel', \\\n"
            "     '' using 't_ms':'rail_dyn_um' with lines lt 3 lw 1 dt 1 title 'rail'\n"
            "unset multiplot\n");
}

static void gp_fig13(FILE *gp, const wr_repro_figure *f, const repro_ctx *c)
{
    (void)c;
    (void)f;
    fprintf(gp,
            "set multiplot layout 2,1 title 'TM 852 Fig. 13 (wrsim): contact force spectra, "
            "RECONSTRUCTED corrugated roughness'\n"
            "set logscale x\nset xrange [40:6300]\nset format x '%%g'\n"
            "set xtics ('50' 50, '100' 100, '200' 200, '500' 500, '1000' 1000, '2000' 2000, "
            "'5000' 5000)\n"
            "set xlabel 'one-third octave band centre frequency (Hz)'\n"
            "set ylabel 'force level (dB re 1 N)'\nset key outside right top vertical\n"
            "loads = '10 15 25 35 50 70 100'\n");
    const char *model[2] = {"lin", "nl"}, *mtitle[2] = {"(a) linear contact model",
                                                        "(b) non-linear contact model"};
    for (int m = 0; m < 2; m++)
        fprintf(gp,
                "set title '%s'\n"
                "plot for [i=1:7] 'fig13.csv' using 'f_centre_Hz':sprintf('L_%s_%%skN_dB_re_1N', "
                "word(loads, i)) with linespoints lt i pt 7 ps 0.5 dt 1 "
                "title sprintf('W = %%s kN', word(loads, i))\n",
                mtitle[m], model[m]);
    fprintf(gp, "unset multiplot\n");
}

static void gp_fig14(FILE *gp, const wr_repro_figure *f, const repro_ctx *c)
{
    double lo = fig_value(f, "dL_mean_min_dB"), hi = fig_value(f, "dL_mean_max_dB");
    static const char *const SPEC_LABELS[WR_TM852_NSPECTRA] = {
        "cast-iron block braked wheel on good track, 100 km/h", "intermediate roughness",
        "corrugated rail, 140 km/h", "extreme roughness (2 x corrugated)"};
    (void)c;
    fprintf(gp, "set yrange [%g:%g]\n", floor(lo) - 0.5, ceil(hi) + 0.5);
    fprintf(gp,
            "set multiplot layout 2,2 title 'TM 852 Fig. 14 (wrsim): L_{NL} − L_{L} per band "
            "(RECONSTRUCTED spectra)'\n"
            "set logscale x\nset xrange [40:6300]\nset format x '%%g'\n"
            "set xtics ('50' 50, '100' 100, '200' 200, '500' 500, '1000' 1000, '2000' 2000, "
            "'5000' 5000)\n"
            "set xlabel 'band centre frequency (Hz)'\nset ylabel 'L_{NL} − L_{L} (dB)'\n"
            "set key bottom left font ',8' samplen 2\n"
            "loads = '10 15 25 35 50 70 100'\n");
    static const char *letters = "abcd";
    for (int s = 0; s < WR_TM852_NSPECTRA; s++)
        fprintf(gp,
                "set title '(%c) %s'\n"
                "plot for [i=1:7] 'fig14.csv' using 'f_centre_Hz':sprintf('dL_%s_%%skN_dB', "
                "word(loads, i)) with linespoints lt i pt 7 ps 0.4 dt 1 "
                "title sprintf('%%s kN', word(loads, i)), 0 with lines lt 7 lw 1 notitle\n",
                letters[s], SPEC_LABELS[s], wr_tm852_spectrum_name(s));
    fprintf(gp, "unset multiplot\n");
}

static void gp_fig15(FILE *gp, const wr_repro_figure *f, const repro_ctx *c)
{
    (void)f;
    fprintf(gp,
            "set multiplot layout 2,1 title 'TM 852 Fig. 15 (wrsim): RECONSTRUCTED spectra, "
            "W = 10-100 kN'\n"
            "set xlabel 'r.m.s. roughness (≥ 250 Hz) / static contact deflection u_0'\n"
            "set xrange [0:*]\nset key top center\n"
            "# the paper's thresholds: mean |dL| negligible below about 0.35 u0 (15a), loss of\n"
            "# contact significant only above about 0.5 u0 (15b); TM 852 section 4.2\n"
            "set arrow 1 from 0.35, graph 0 to 0.35, graph 1 nohead lc rgb '#444444' dt 2 lw 1\n"
            "set arrow 2 from 0.5, graph 0 to 0.5, graph 1 nohead lc rgb '#444444' dt 4 lw 1\n"
            "set label 1 '0.35 u_0' at 0.35, graph 0.95 offset 0.5,0 font ',9'\n"
            "set label 2 '0.5 u_0' at 0.5, graph 0.88 offset 0.5,0 font ',9'\n"
            "set label 3 'points: mean over %d realisation(s); error bars: min to max' "
            "at graph 0.99, graph 0.04 right font ',9'\n"
            "names = 'tread-braked intermediate corrugated extreme'\n"
            "pts = '2 1 3 6'\n"
            "set title '(a) mean over the bands of |L_{NL} − L_{L}|'\n"
            "set ylabel 'mean |L_{NL} − L_{L}| (dB)'\n"
            "sel(s, col) = strcol('spectrum') eq word(names, s) ? column(col) : NaN\n"
            "plot for [s=1:4] 'fig15.csv' using 'rms_over_u0':(sel(s, 'mean_abs_dL_dB')):"
            "(sel(s, 'mean_abs_dL_min_dB')):(sel(s, 'mean_abs_dL_max_dB')) with yerrorbars "
            "lt s dt 1 pt (word(pts, s)+0) ps 1.5 title word(names, s)\n"
            "set title '(b) percentage of the time with the contact fully unloaded'\n"
            "set ylabel 'loss of contact (%% of time)'\n"
            "plot for [s=1:4] 'fig15.csv' using 'rms_over_u0':(sel(s, "
            "'loss_of_contact_percent')):(sel(s, 'loss_of_contact_min_percent')):(sel(s, "
            "'loss_of_contact_max_percent')) with yerrorbars lt s dt 1 pt (word(pts, s)+0) "
            "ps 1.5 title word(names, s)\n"
            "unset multiplot\n",
            c->nreal);
}

typedef void (*gp_fn)(FILE *gp, const wr_repro_figure *f, const repro_ctx *c);

/* Plot size (pixels) and script of each figure. */
static const struct {
    const char *id;
    int width, height;
    gp_fn fn;
} PLOTS[] = {
    {"fig02", 900, 900, gp_fig02},   {"fig03", 900, 900, gp_fig03},
    {"fig04", 800, 560, gp_fig04},   {"fig05", 900, 1000, gp_fig05},
    {"fig06", 900, 1200, gp_fig_history}, {"fig07", 900, 1000, gp_fig_history},
    {"fig08", 900, 1000, gp_fig_history}, {"fig09", 900, 1000, gp_fig09},
    {"fig10", 900, 1000, gp_fig10},  {"fig11", 900, 650, gp_fig11},
    {"fig12", 900, 1000, gp_fig12},  {"fig13", 900, 1000, gp_fig13},
    {"fig14", 1100, 900, gp_fig14},  {"fig15", 900, 1000, gp_fig15},
};

/* table2.md: Table 2 beside the refit, and the fit errors (table2_fit). */
static void table2_md(repro_ctx *c, const wr_table *t, const wr_table *e)
{
    FILE *md = repro_open(c, "table2.md");
    if (!md) return;
    int cf = wr_table_column(e, "fit_points"), cr = wr_table_column(e, "rms_dB"),
        cm = wr_table_column(e, "max_dB"), cfm = wr_table_column(e, "f_max_dB_Hz"),
        crd = wr_table_column(e, "rms_deg"), cmd = wr_table_column(e, "max_deg"),
        cn = wr_table_column(e, "n");
    fprintf(md, "# TM 852 Table 2: parameters of the MDOF track model, beside wrsim's refit\n\n"
                "H(s) = (b1 s^3 + b2 s^2 + b3 s + b4) / (s^4 + a1 s^3 + a2 s^2 + a3 s + a4), H "
                "in m/N. The refit is wrsim's invfreqs-style fit (Levy, Sanathanan-Koerner, "
                "damped Gauss-Newton; weights 1/|h|^2) of the continuous Table 1 track over %d "
                "log-spaced points 50-5000 Hz.\n\n"
                "| coefficient | unit | paper (Table 2) | wrsim refit | refit / paper |\n"
                "|---|---|---|---|---|\n",
            (int)wr_table_value(e, 0, cf));
    for (int r = 0; r < t->nrows; r++) {
        double pv = wr_table_value(t, r, 2), rv = wr_table_value(t, r, 3);
        fprintf(md, "| %s | %s | %.3g | %.3g | %.3f |\n", wr_table_text(t, r, 0),
                wr_table_text(t, r, 1), pv, rv, rv / pv);
    }
    /* rows of table2_fit: Table 2, the refit, vector fits */
    fprintf(md, "\n| error against the continuous track (50-5000 Hz) | Table 2 | refit |\n"
                "|---|---|---|\n"
                "| rms magnitude error (dB) | %.3f | %.3f |\n"
                "| max magnitude error (dB) | %.3f (at %.0f Hz) | %.3f (at %.0f Hz) |\n"
                "| rms phase error (deg) | %.2f | %.2f |\n"
                "| max phase error (deg) | %.2f | %.2f |\n",
            wr_table_value(e, 0, cr), wr_table_value(e, 1, cr), wr_table_value(e, 0, cm),
            wr_table_value(e, 0, cfm), wr_table_value(e, 1, cm), wr_table_value(e, 1, cfm),
            wr_table_value(e, 0, crd), wr_table_value(e, 1, crd), wr_table_value(e, 0, cmd),
            wr_table_value(e, 1, cmd));
    fprintf(md, "\nHigher orders (vector fitting, m = n - 1):");
    for (int r = 2; r < e->nrows; r++)
        fprintf(md, " n = %d: rms %.3f dB, max %.3f dB%s", (int)wr_table_value(e, r, cn),
                wr_table_value(e, r, cr), wr_table_value(e, r, cm),
                r + 1 < e->nrows ? ";" : ".\n");
    repro_close(c, md);
}

int repro_write_figures(repro_ctx *c)
{
    const wr_repro_result *res = c->res;
    for (int i = 0; i < res->nfigs; i++) {
        const wr_repro_figure *lf = &res->figs[i];
        size_t k = 0;
        while (k < sizeof PLOTS / sizeof *PLOTS && strcmp(PLOTS[k].id, lf->id)) k++;
        if (k == sizeof PLOTS / sizeof *PLOTS) continue; /* no plot for it */
        repro_fig *fig = repro_fig_new(c, lf->id, PLOTS[k].width, PLOTS[k].height, lf->title);
        if (!fig) break;
        snprintf(fig->caption, sizeof fig->caption, "%s", lf->caption);
        if (!lf->computed) {
            snprintf(fig->reason, sizeof fig->reason, "%s", lf->reason);
            continue;
        }
        int bad = 0;
        for (int j = 0; j < lf->ntables && !bad; j++) {
            FILE *fp = repro_fig_csv(c, fig, lf->tables[j]->name);
            if (!fp) {
                bad = 1;
                break;
            }
            repro_table_csv(fp, lf->tables[j]);
            bad = repro_close(c, fp) != 0;
        }
        if (bad) continue;
        FILE *gp = repro_gp_begin(c, fig);
        if (!gp) continue;
        PLOTS[k].fn(gp, lf, c);
        repro_gp_end(c, fig, gp);
    }
    const wr_table *t2 = wr_repro_table_get(res, "table2.csv");
    const wr_table *t2e = wr_repro_table_get(res, "table2_fit");
    if (t2 && t2e) {
        FILE *fp = repro_open(c, "table2.csv");
        if (fp) {
            repro_table_csv(fp, t2);
            repro_close(c, fp);
        }
        table2_md(c, t2, t2e);
    }
    return c->io_failed ? -1 : 0;
}
