"""Shared by the plot scripts: labels, grid, legend and the PNG write."""


def finish(fig, ax, title, xlabel, ylabel, png):
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, which="both", lw=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(png, dpi=130)
