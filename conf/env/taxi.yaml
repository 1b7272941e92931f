# Gymnasium's Taxi-v4 (500 states), shown as 25 taxi cells x 20 (passenger, destination) pairs
family: tabular
name: taxi
max_steps: 200
