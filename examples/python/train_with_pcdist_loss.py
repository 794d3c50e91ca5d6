"""A PyTorch training loop with a pcdist loss: a small network learns to fold a fixed 2-D grid into a
target point cloud (a FoldingNet-style decoder), trained with the SWD loss, then scored by Chamfer.

    python examples/python/train_with_pcdist_loss.py [--steps 200] [--loss swd|cd|emd]
"""
import argparse

import torch

import pcdist.torch


def target_cloud(n, generator):
    """An ellipsoid shell: the shape the network learns."""
    p = torch.randn(n, 3, generator=generator)
    return p / p.norm(dim=1, keepdim=True) * torch.tensor([2.0, 1.0, 0.5])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--points", type=int, default=1024)
    ap.add_argument("--loss", choices=["swd", "cd", "emd"], default="swd")
    args = ap.parse_args()
    torch.manual_seed(0)
    g = torch.Generator().manual_seed(1)
    target = target_cloud(args.points, g)
    side = int(args.points ** 0.5)
    grid = torch.stack(torch.meshgrid(torch.linspace(-1, 1, side), torch.linspace(-1, 1, side), indexing="ij"), -1)
    grid = grid.reshape(-1, 2)[: args.points]
    target = target[: len(grid)]
    net = torch.nn.Sequential(torch.nn.Linear(2, 128), torch.nn.ReLU(), torch.nn.Linear(128, 128), torch.nn.ReLU(),
                              torch.nn.Linear(128, 3))
    loss_fn = {"swd": pcdist.torch.nn.SWDLoss(projections=64), "cd": pcdist.torch.nn.ChamferLoss(),
               "emd": pcdist.torch.nn.EMDLoss()}[args.loss]
    optimiser = torch.optim.Adam(net.parameters(), lr=1e-3)
    chamfer = pcdist.torch.nn.ChamferLoss()
    start = chamfer(net(grid), target).item()
    for step in range(args.steps):
        optimiser.zero_grad()
        loss = loss_fn(net(grid), target)
        loss.backward()
        optimiser.step()
        if step % 50 == 0:
            print(f"step {step:4d}  {args.loss} {loss.item():.4f}")
    end = chamfer(net(grid), target).item()
    print(f"chamfer to the target: {start:.4f} -> {end:.4f}")


if __name__ == "__main__":
    main()
