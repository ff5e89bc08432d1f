/*
 * `wrsim batch` over MPI ranks (built when CMake finds MPI; WRSIM_HAVE_MPI).
 *
 * Dynamic scheduling, because cases differ in cost by 100x or more: rank 0 holds the list of
 * rows to run. Every rank (rank 0 included) runs a pool of --jobs child processes. A rank
 * other than 0 with free slots sends a request (TAG_REQ: how many rows it can take) and gets
 * back at most that many row numbers (TAG_WORK; none means the list is exhausted), so a rank
 * that drew cheap cases simply asks again sooner. Each finished case goes back to rank 0 as
 * one message (TAG_RES: row, exit code, whether it was killed, and the captured stdout and
 * stderr), and rank 0 alone commits it to the journal and finally writes results.csv. Rows,
 * not arrival order, index everything rank 0 keeps, so the output is the single-process
 * output byte for byte. Per-case --out files are written by the rank that ran the case, into
 * DIR/cases/<row>/ (DIR on a file system all ranks share), and synced before the result is
 * sent, so a committed case's files are durable.
 *
 * Rank 0 never blocks: it polls its children with a 2 ms timeout and MPI_Iprobe's for
 * messages in between. Workers block only when they have nothing running and wait for rows.
 */
#include <mpi.h>
#include <stdlib.h>
#include <string.h>

#include "batch.h"

enum { TAG_REQ = 11, TAG_WORK = 12, TAG_RES = 13 };

static int inited;

int cli_batch_mpi_init(int *argc, char ***argv, int *rank, int *size)
{
    static const char *vars[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE",
                                 "MPI_LOCALNRANKS"};
    int launched = 0;
    for (size_t i = 0; i < sizeof vars / sizeof *vars; i++) launched |= getenv(vars[i]) != NULL;
    *rank = 0;
    *size = 1;
    if (!launched) return 0; /* not started by mpirun/srun: one process, no MPI */
    if (MPI_Init(argc, argv) != MPI_SUCCESS) return 0;
    inited = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, rank);
    MPI_Comm_size(MPI_COMM_WORLD, size);
    return *size > 1;
}

void cli_batch_mpi_finalize(void)
{
    if (inited) MPI_Finalize();
    inited = 0;
}

int cli_batch_mpi_agree(int v)
{
    int out = v;
    if (inited) MPI_Allreduce(&v, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return out;
}

int cli_batch_mpi_bcast_bytes(char **bytes, size_t *n)
{
    long long len = (long long)*n;
    MPI_Bcast(&len, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
    int rank;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    if (rank != 0) {
        *bytes = malloc((size_t)len + 1);
        *n = (size_t)len;
    }
    int ok = *bytes != NULL, all = 0;
    MPI_Allreduce(&ok, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (!all) return -1;
    for (long long off = 0; off < len; off += 1 << 30) {
        int k = (int)(len - off < (1 << 30) ? len - off : (1 << 30));
        MPI_Bcast(*bytes + off, k, MPI_BYTE, 0, MPI_COMM_WORLD);
    }
    return 0;
}

/* A result as one message (cli/batch_msg.c). */
static int send_result(int row, const cli_batch_done *d)
{
    size_t n = cli_batch_result_size(d);
    char *m = malloc(n);
    if (!m) return -1;
    cli_batch_result_encode(row, d, m);
    int rc = MPI_Send(m, (int)n, MPI_BYTE, 0, TAG_RES, MPI_COMM_WORLD) == MPI_SUCCESS ? 0 : -1;
    free(m);
    return rc;
}

static int recv_result(const MPI_Status *st, int nrows, cli_batch_commit_fn commit, void *ctx)
{
    int n;
    MPI_Get_count(st, MPI_BYTE, &n);
    char *m = malloc((size_t)n + 2);
    if (!m) return -1;
    MPI_Recv(m, n, MPI_BYTE, st->MPI_SOURCE, TAG_RES, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    int row, rc;
    cli_batch_done d;
    if (n < 0 || cli_batch_result_decode(m, (size_t)n, nrows, &row, &d)) {
        cli_error("batch", "a malformed result message (%d bytes) from rank %d", n,
                     st->MPI_SOURCE);
        rc = -1;
    } else {
        rc = commit(ctx, row, &d);
    }
    free(m);
    return rc;
}

static int master(const cli_batch_state *b, int validate, const int *todo, int ntodo, int size,
                  cli_batch_commit_fn commit, void *ctx)
{
    cli_batch_pool *pool;
    if (cli_batch_pool_create(b->jobs, b->threads, &pool)) return -1;
    int next = 0, handed = 0, received = 0, finished_workers = 0, rc = 0, stop = 0;
    while (received < handed || (!stop && next < ntodo) || finished_workers < size - 1) {
        while (!stop && next < ntodo && cli_batch_pool_free_slots(pool) > 0) {
            int was = next;
            if (cli_batch_start_next(b, pool, todo, ntodo, &next, validate,
                                    cli_batch_group_size(b, ntodo - next, size * b->jobs))) {
                handed += next - was;
                stop = 1; /* hand out nothing more; collect what runs */
                rc = -1;
                break;
            }
            handed += next - was;
        }
        for (;;) {
            int flag;
            MPI_Status st;
            MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
            if (!flag) break;
            if (st.MPI_TAG == TAG_REQ) {
                int want; /* free slots */
                MPI_Recv(&want, 1, MPI_INT, st.MPI_SOURCE, TAG_REQ, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
                /* free slots: 1..jobs (every rank has the same --jobs); a group of rows per
                 * slot with --lanes (the rank groups them) */
                want = want < 1 ? 1 : want > b->jobs ? b->jobs : want;
                want *= cli_batch_group_size(b, ntodo - next, size * b->jobs);
                int k = stop ? 0 : ntodo - next < want ? ntodo - next : want;
                MPI_Send(todo + next, k, MPI_INT, st.MPI_SOURCE, TAG_WORK, MPI_COMM_WORLD);
                next += k;
                handed += k;
                if (k == 0) finished_workers++;
            } else if (st.MPI_TAG == TAG_RES) {
                if (recv_result(&st, b->table.nrows, commit, ctx)) rc = -1;
                received++;
            }
        }
        cli_batch_done d;
        int w = cli_batch_pool_wait(pool, 2, &d);
        if (w < 0) {
            rc = -1;
            stop = 1;
        }
        if (w == 1) {
            int r = (int)d.tag;
            if (!validate && !d.signaled && cli_batch_finish_row(b, r)) rc = -1;
            if (commit(ctx, r, &d)) rc = -1;
            received++;
        }
        commit(ctx, -1, NULL);
    }
    cli_batch_pool_destroy(pool);
    return rc;
}

static int worker(const cli_batch_state *b, int validate)
{
    cli_batch_pool *pool;
    if (cli_batch_pool_create(b->jobs, b->threads, &pool)) return -1;
    int nomore = 0, asked = 0, rc = 0;
    /* rows given and not yet started: rows[qnext..nrows) */
    int *rows = malloc(sizeof *rows * (size_t)b->jobs * WR_BATCH_GROUP_MAX);
    int nrows = 0, qnext = 0;
    if (!rows) return -1;
    for (;;) {
        while (qnext < nrows && cli_batch_pool_free_slots(pool) > 0) {
            int was = qnext;
            if (cli_batch_start_next(b, pool, rows, nrows, &qnext, validate,
                                    (nrows - qnext + cli_batch_pool_free_slots(pool) - 1) /
                                        cli_batch_pool_free_slots(pool))) {
                /* report them as failed so that rank 0 still counts every row */
                for (int i = was; i < qnext; i++) {
                    cli_batch_done d = {.tag = rows[i], .exit_code = 2, .out = "", .err = "wrsim batch: error: cannot start the case\n", .nerr = 42};
                    send_result(rows[i], &d);
                }
                rc = -1;
            }
        }
        int free_slots = cli_batch_pool_free_slots(pool);
        if (!nomore && !asked && free_slots > 0 && qnext == nrows) {
            MPI_Send(&free_slots, 1, MPI_INT, 0, TAG_REQ, MPI_COMM_WORLD);
            asked = 1;
        }
        if (asked) {
            int flag = 0;
            MPI_Status st;
            if (cli_batch_pool_running(pool) == 0)
                MPI_Probe(0, TAG_WORK, MPI_COMM_WORLD, &st), flag = 1;
            else
                MPI_Iprobe(0, TAG_WORK, MPI_COMM_WORLD, &flag, &st);
            if (flag) {
                int k;
                MPI_Get_count(&st, MPI_INT, &k);
                const int cap = b->jobs * WR_BATCH_GROUP_MAX;
                int *got = k > cap && k > 0 ? malloc(sizeof *got * (size_t)k) : rows;
                if (!got) { rc = -1; break; }
                MPI_Recv(got, k, MPI_INT, 0, TAG_WORK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
                if (got != rows || cli_batch_work_check(rows, k, cap, b->table.nrows)) {
                    if (got != rows) free(got);
                    cli_error("batch", "a malformed work message (%d rows) from rank 0", k);
                    rc = -1;
                    break;
                }
                asked = 0;
                nrows = k;
                qnext = 0;
                if (k == 0) nomore = 1;
                continue; /* start them */
            }
        }
        if (nomore && cli_batch_pool_running(pool) == 0) break;
        cli_batch_done d;
        int w = cli_batch_pool_wait(pool, asked ? 2 : -1, &d);
        if (w < 0) {
            rc = -1;
            break;
        }
        if (w == 1) {
            int r = (int)d.tag;
            if (!validate && !d.signaled && cli_batch_finish_row(b, r)) {
                d.exit_code = 2;
                d.signaled = 1; /* not durable: do not commit, run again on --resume */
                rc = -1;
            }
            if (send_result(r, &d)) rc = -1;
        }
    }
    free(rows);
    cli_batch_pool_destroy(pool);
    return rc;
}

int cli_batch_mpi_run(const cli_batch_state *b, int validate, const int *todo, int ntodo,
                     cli_batch_commit_fn commit, void *ctx)
{
    int rank, size;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    int rc = rank == 0 ? master(b, validate, todo, ntodo, size, commit, ctx) : worker(b, validate);
    return cli_batch_mpi_agree(rc ? 1 : 0) ? -1 : 0;
}
