"""`python3 -m openmla.campaign run --matrix M --out DIR [--workers N | --scheduler ADDR]` and
`python3 -m openmla.campaign operability DIR` (also `mla campaign ...`). Exit status 2 for a bad
matrix, flag or folder (named before any case runs), 1 when a case failed, else 0."""
import argparse
import sys


def _positive_int(text):
    try:
        value = int(text, 10)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not an integer") from None
    if not 1 <= value <= 1024:
        raise argparse.ArgumentTypeError(f"'{text}' is out of range [1, 1024]")
    return value


def _fraction(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a decimal number") from None
    if not 0.0 < value <= 1.0 or text.strip().lower().startswith(("0x", "-0x", "+0x")):
        raise argparse.ArgumentTypeError(f"'{text}' is out of range (0, 1]")
    return value


def main(argv=None):
    parser = argparse.ArgumentParser(prog="mla campaign", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run the cases of a matrix not yet in DIR/results.jsonl")
    run.add_argument("--matrix", required=True, help="campaign matrix (YAML, docs/campaign.md)")
    run.add_argument("--out", required=True, help="campaign folder (results.jsonl)")
    where = run.add_mutually_exclusive_group()
    where.add_argument("--workers", type=_positive_int, default=2,
                       help="workers of the embedded LocalCluster (default 2)")
    where.add_argument("--scheduler", help="address of a running Dask scheduler (tcp://HOST:8786)")
    where.add_argument("--serial", action="store_true", help="run the cases here, one by one")
    run.add_argument("--retry-failed", action="store_true",
                     help="run the cases recorded as failed again")
    op = sub.add_parser("operability", help="operability tables, envelopes, heat maps, report")
    op.add_argument("dir", help="campaign folder")
    op.add_argument("--success-threshold", type=_fraction, default=0.8,
                    help="success rate from which a cell is operable (default 0.8)")
    args = parser.parse_args(argv)

    from .matrix import MatrixError
    try:
        if args.command == "run":
            from .runner import run_campaign
            counts = run_campaign(args.matrix, args.out, workers=args.workers,
                                  scheduler=args.scheduler, serial=args.serial,
                                  retry_failed=args.retry_failed)
            return 1 if counts["failed"] else 0
        from .operability import write_operability
        write_operability(args.dir, args.success_threshold, stream=sys.stdout)
        return 0
    except (MatrixError, ValueError) as e:
        print(f"mla campaign {args.command}: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
