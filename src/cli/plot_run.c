/* ftanalyze plot: the private mkdtemp directory (removed on every exit
 * path, also on a fatal signal), gnuplot run as a child in it with its
 * script on a pipe, and the image copied to the output through
 * cli_out_open. */
#define _GNU_SOURCE             /* posix_spawn_file_actions_addchdir_np */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>
#include "cli.h"
#include "ftanalyze/diag.h"
#include "plot.h"

extern char **environ;

/* The private directory and its files, for the signal handler too. */
static char tmpdir[PATH_MAX];
static const char *const tmpnames[PLOT_NTMP] = {"data", "cont", "arm", "image", "kdet"};
char plot_tmppaths[PLOT_NTMP][PATH_MAX + 8];
static volatile pid_t gnuplot_pid;
static struct sigaction old_actions[NSIG];
static const int cleanup_signals[] = {SIGHUP, SIGINT, SIGQUIT, SIGPIPE, SIGALRM, SIGTERM, SIGUSR1, SIGUSR2};
#define NCLEANUP (int)(sizeof cleanup_signals / sizeof cleanup_signals[0])

static void remove_tmpdir(void)
{
	if (!tmpdir[0])
		return;
	for (int i = 0; i < PLOT_NTMP; i++)
		unlink(plot_tmppaths[i]);
	rmdir(tmpdir);
}

/* Remove the directory (async-signal-safe calls only), then hand the
 * signal to the handler before ours: output.c's, which removes the
 * output's temporary and ends the process. */
static void on_signal(int sig)
{
	int saved = errno;

	if (gnuplot_pid > 0)
		kill(gnuplot_pid, SIGTERM);
	remove_tmpdir();
	errno = saved;
	if (old_actions[sig].sa_handler != SIG_DFL && old_actions[sig].sa_handler != SIG_IGN) {
		old_actions[sig].sa_handler(sig);
	}
	signal(sig, SIG_DFL);
	raise(sig);
	_exit(128 + sig);
}

int plot_tmpdir_make(void)
{
	const char *base = getenv("TMPDIR");
	struct sigaction sa;

	if (!base || !*base)
		base = "/tmp";
	if (snprintf(tmpdir, sizeof tmpdir, "%s/ftanalyze-plot.XXXXXX", base) >= (int)sizeof tmpdir) {
		tmpdir[0] = 0;
		return ft_error("plot: TMPDIR is too long"), EXIT_DATA;
	}
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_signal;
	sa.sa_flags = SA_RESETHAND | SA_NODEFER;
	sigemptyset(&sa.sa_mask);
	for (int i = 0; i < NCLEANUP; i++) {
		int s = cleanup_signals[i];
		if (sigaction(s, NULL, &old_actions[s]) == 0 && old_actions[s].sa_handler != SIG_IGN)
			sigaction(s, &sa, NULL);
	}
	if (!mkdtemp(tmpdir)) {
		int e = errno;
		ft_error_at(tmpdir, 0, "cannot create a temporary directory: %s", strerror(e));
		tmpdir[0] = 0;
		return EXIT_DATA;
	}
	for (int i = 0; i < PLOT_NTMP; i++)
		snprintf(plot_tmppaths[i], sizeof plot_tmppaths[i], "%s/%s", tmpdir, tmpnames[i]);
	return 0;
}

void plot_tmpdir_end(void)
{
	remove_tmpdir();
	tmpdir[0] = 0;
	for (int i = 0; i < NCLEANUP; i++) {
		int s = cleanup_signals[i];
		if (old_actions[s].sa_handler != SIG_IGN)
			sigaction(s, &old_actions[s], NULL);
	}
}

/* Run gnuplot in the directory with the script on its standard input and
 * its standard output on our standard error.  0, or the exit status after
 * a message. */
int plot_run_gnuplot(const struct input *in, const struct opts *o, const char *style, const char *labels,
                       const char *lv, bool arm)
{
	posix_spawn_file_actions_t fa;
	int p[2], status, err;
	pid_t pid;
	char *args[] = {"gnuplot", NULL};
	FILE *g;
	struct sigaction ign, oldpipe;

	if (pipe2(p, O_CLOEXEC) != 0)
		return ft_error("plot: cannot create a pipe: %s", strerror(errno)), EXIT_DATA;
	posix_spawn_file_actions_init(&fa);
	posix_spawn_file_actions_adddup2(&fa, p[0], STDIN_FILENO);
	posix_spawn_file_actions_adddup2(&fa, STDERR_FILENO, STDOUT_FILENO);
	posix_spawn_file_actions_addchdir_np(&fa, tmpdir);
	err = posix_spawnp(&pid, "gnuplot", &fa, NULL, args, environ);
	posix_spawn_file_actions_destroy(&fa);
	close(p[0]);
	if (err) {
		close(p[1]);
		if (err == ENOENT)
			ft_error("plot: gnuplot not found: install it (Debian: apt-get install gnuplot-nox) "
			         "or put it on PATH");
		else
			ft_error("plot: cannot run gnuplot: %s", strerror(err));
		return EXIT_DATA;
	}
	gnuplot_pid = pid;
	/* a gnuplot that ends early closes the pipe: its status says why */
	memset(&ign, 0, sizeof ign);
	ign.sa_handler = SIG_IGN;
	sigaction(SIGPIPE, &ign, &oldpipe);
	if ((g = fdopen(p[1], "w"))) {
		plot_script(g, in, o, style, labels, lv, arm);
		fclose(g);
	} else {
		close(p[1]);
	}
	sigaction(SIGPIPE, &oldpipe, NULL);
	while (waitpid(pid, &status, 0) < 0)
		if (errno != EINTR) {
			status = -1;
			break;
		}
	gnuplot_pid = 0;
	if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
		if (status != -1 && WIFSIGNALED(status))
			ft_error("plot: gnuplot ended by signal %d", WTERMSIG(status));
		else
			ft_error("plot: gnuplot failed (exit status %d)", status == -1 ? -1 : WEXITSTATUS(status));
		return EXIT_DATA;
	}
	return 0;
}

/* Copy the image to the output. */
int plot_publish(const char *output)
{
	cli_out o;
	FILE *img = fopen(plot_tmppaths[PLOT_IMAGE], "rb"), *out;
	char buf[1 << 16];
	size_t n, total = 0;

	if (!img)
		return ft_error("plot: gnuplot wrote no image"), EXIT_DATA;
	if (!(out = cli_out_open(&o, output))) {
		fclose(img);
		return EXIT_DATA;
	}
	while ((n = fread(buf, 1, sizeof buf, img)) > 0) {
		fwrite(buf, 1, n, out);
		total += n;
	}
	fclose(img);
	if (!total) {
		ft_error("plot: gnuplot wrote an empty image");
		return cli_out_close(&o, EXIT_DATA);
	}
	return cli_out_close(&o, 0);
}
